#pragma once
// From the project's [[device]] tables to the Modbus pollers: register maps expanded
// (adapters/modbus/register_map.h), devices grouped into lines (one per TCP device, one
// per serial port), signals registered, one ModbusSource per line.

#include <memory>
#include <vector>

#include "adapters/source.h"
#include "models/diagnostic.h"
#include "models/signal_registry.h"
#include "runtime/project.h"

namespace fovea::runtime::detail {

// Registers every signal of every device (source = the device, expected period = the poll
// period) and makes one poller per line. Errors (a signal name taken) go to `diagnostics`.
std::vector<std::unique_ptr<adapters::Source>> make_modbus_sources(
    const Project& project, models::SignalRegistry& registry, models::Diagnostics& diagnostics);

}  // namespace fovea::runtime::detail
