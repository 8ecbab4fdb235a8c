#pragma once
// From the project's [[device]] tables to the Modbus poller's plain configs: register
// entries with `count` expanded into points, devices grouped into lines (one per TCP
// device, one per serial port), signals registered, one ModbusSource per line.

#include <memory>
#include <vector>

#include "adapters/modbus/config.h"
#include "adapters/source.h"
#include "models/diagnostic.h"
#include "models/signal_registry.h"
#include "runtime/project.h"

namespace fovea::runtime::detail {

struct ModbusMap {
    adapters::modbus::DeviceConfig device;  // settings and expanded polls
    // origin[poll][point]: the register entry each point came from (for messages).
    std::vector<std::vector<const ModbusRegisterConfig*>> origin;
};

// Expands `count`: point k of a register entry is named signal + k and sits k widths (for
// type "bit": k bits) after the entry's address. The result points into `dev`.
ModbusMap expand_device(const DeviceConfig& dev);
adapters::modbus::Transport transport_of(const DeviceConfig& dev);

// Registers every signal of every device (source = the device, expected period = the poll
// period) and makes one poller per line. Errors (a signal name taken) go to `diagnostics`.
std::vector<std::unique_ptr<adapters::Source>> make_modbus_sources(
    const Project& project, models::SignalRegistry& registry, models::Diagnostics& diagnostics);

}  // namespace fovea::runtime::detail
