#pragma once
// From a [[bus]] kind = "socketcan" table to a running SocketCanSource: the bus's own
// health signals (<bus>.bus_state, .tx_errors, .rx_errors, .frames_dropped) and the
// signals of its DBC databases registered, the decoder wired in, recording set up.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>

#include "adapters/source.h"
#include "models/diagnostic.h"
#include "models/signal_registry.h"
#include "runtime/project.h"

namespace fovea::runtime::detail {

// `record_dir`: where to record (the command line's --record, else [record] dir; none:
// no recording). Errors (a DBC that does not load, a name taken) go to `diagnostics`.
std::unique_ptr<adapters::Source> make_socketcan_source(
    const adapters::can::BusConfig& bus, std::uint16_t bus_index, const Project& project,
    const std::optional<std::filesystem::path>& record_dir, models::SignalRegistry& registry,
    models::Diagnostics& diagnostics);

}  // namespace fovea::runtime::detail
