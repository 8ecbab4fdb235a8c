#include "runtime/detail/modbus_devices.h"

#include <map>

#include <fmt/format.h>

#include "adapters/modbus/modbus_source.h"

namespace fovea::runtime::detail {

namespace modbus = adapters::modbus;

adapters::modbus::Transport transport_of(const DeviceConfig& dev) {
    return dev.kind == DeviceConfig::Kind::ModbusRtu ? modbus::Transport::Rtu
                                                     : modbus::Transport::Tcp;
}

ModbusMap expand_device(const DeviceConfig& dev) {
    ModbusMap map;
    map.device = dev.settings;
    map.device.name = dev.name;
    map.device.polls.clear();
    for (const ModbusPollConfig& poll : dev.polls) {
        modbus::PollGroupConfig group;
        group.name = poll.name;
        group.period_ns = poll.period_ns;
        auto& origin = map.origin.emplace_back();
        for (const ModbusRegisterConfig& reg : poll.registers) {
            const int width = modbus::width_of(reg.point.type);
            for (int k = 0; k < reg.count; ++k) {
                modbus::PointConfig p = reg.point;
                if (reg.count > 1) p.signal += std::to_string(k);
                if (p.type == modbus::DataType::Bit) {
                    const int bit = reg.point.bit + k;
                    p.address = reg.point.address + bit / 16;
                    p.bit = static_cast<std::uint8_t>(bit % 16);
                } else {
                    p.address =
                        reg.point.address + k * width;  // past 65535: check_device() says so
                }
                group.points.push_back(std::move(p));
                origin.push_back(&reg);
            }
        }
        map.device.polls.push_back(std::move(group));
    }
    return map;
}

namespace {

modbus::LineConfig line_for(const DeviceConfig& dev) {
    modbus::LineConfig line;
    line.transport = transport_of(dev);
    line.host = dev.host;
    line.port = dev.port;
    line.connect_timeout_ns = dev.connect_timeout_ns;
    line.serial = dev.serial;
    line.baud = dev.baud;
    line.parity = dev.parity;
    line.data_bits = dev.data_bits;
    line.stop_bits = dev.stop_bits;
    return line;
}

void register_signals(const DeviceConfig& dev, ModbusMap& map, models::SignalRegistry& registry,
                      models::Diagnostics& diagnostics) {
    for (std::size_t g = 0; g < map.device.polls.size(); ++g) {
        auto& group = map.device.polls[g];
        for (std::size_t i = 0; i < group.points.size(); ++i) {
            modbus::PointConfig& p = group.points[i];
            const ModbusRegisterConfig& origin = *map.origin[g][i];
            models::SignalInfo info{.name = p.signal,
                                    .unit = origin.unit,
                                    .source = dev.name,
                                    .expected_period_ns = group.period_ns,
                                    .description = origin.description};
            if (p.type == modbus::DataType::Bool || p.type == modbus::DataType::Bit)
                info.min = 0, info.max = 1;
            auto id = registry.add(std::move(info));
            if (!id) {
                diagnostics.error(origin.where.file, origin.where.line, origin.where.column,
                                  fmt::format("[[device]] '{}': {}", dev.name, id.error().message));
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
    for (const DeviceConfig& dev : project.devices) {
        ModbusMap map = expand_device(dev);
        register_signals(dev, map, registry, diagnostics);
        std::size_t index = lines.size();
        if (dev.kind == DeviceConfig::Kind::ModbusRtu) {
            const auto [it, inserted] = by_port.emplace(dev.serial, lines.size());
            index = it->second;
        }
        if (index == lines.size()) {
            lines.push_back(line_for(dev));
            lines.back().name = dev.name;
        } else {
            lines[index].name += "+" + dev.name;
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
