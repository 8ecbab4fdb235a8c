#include "runtime/detail/modbus_devices.h"

#include <map>

#include <fmt/format.h>

#include "adapters/modbus/modbus_source.h"
#include "adapters/modbus/register_map.h"

namespace fovea::runtime::detail {

namespace modbus = adapters::modbus;

namespace {

void register_signals(const modbus::DeviceEntry& dev, modbus::ExpandedDevice& map,
                      models::SignalRegistry& registry, models::Diagnostics& diagnostics) {
    for (std::size_t g = 0; g < map.device.polls.size(); ++g) {
        auto& group = map.device.polls[g];
        for (std::size_t i = 0; i < group.points.size(); ++i) {
            modbus::PointConfig& p = group.points[i];
            const modbus::RegisterEntry& origin = *map.origin[g][i];
            models::SignalInfo info{.name = p.signal,
                                    .unit = origin.unit,
                                    .source = dev.device.name,
                                    .expected_period_ns = group.period_ns,
                                    .description = origin.description,
                                    .group = dev.device.name + "." + group.name};
            if (p.type == modbus::DataType::Bool || p.type == modbus::DataType::Bit)
                info.min = 0, info.max = 1;
            auto id = registry.add(std::move(info));
            if (!id) {
                diagnostics.error(origin.where, fmt::format("[[device]] '{}': {}", dev.device.name,
                                                            id.error().message));
                continue;
            }
            p.id = *id;
        }
    }
}

}  // namespace

std::vector<std::unique_ptr<adapters::Source>> make_modbus_sources(
    const Project& project, models::SignalRegistry& registry, models::Diagnostics& diagnostics) {
    std::vector<modbus::LineConfig> lines;
    std::map<std::string, std::size_t> by_port;  // serial port -> line
    for (const modbus::DeviceEntry& dev : project.devices) {
        modbus::ExpandedDevice map = modbus::expand_device(dev);
        register_signals(dev, map, registry, diagnostics);
        std::size_t index = lines.size();
        if (dev.link.transport == modbus::Transport::Rtu) {
            const auto [it, inserted] = by_port.emplace(dev.link.serial, lines.size());
            index = it->second;
        }
        if (index == lines.size()) {
            modbus::LineConfig& line = lines.emplace_back();
            static_cast<modbus::LinkConfig&>(line) = dev.link;
            line.name = dev.device.name;
        } else {
            lines[index].name += "+" + dev.device.name;
        }
        lines[index].devices.push_back(std::move(map.device));
    }
    std::vector<std::unique_ptr<adapters::Source>> sources;
    if (diagnostics.has_errors()) return sources;
    for (auto& line : lines)
        sources.push_back(std::make_unique<modbus::ModbusSource>(std::move(line)));
    return sources;
}

}  // namespace fovea::runtime::detail
