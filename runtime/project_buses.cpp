// [[bus]] (CAN buses and simulators) and [[device]] (Modbus devices).

#include <fmt/format.h>

#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

void read_buses(TomlReader& top, Project& p, const LoadContext& ctx) {
    UniqueNames names("bus", ctx);
    for (const toml::table* t : top.tables("bus")) {
        TomlReader r(*t, "[[bus]]", ctx.file, ctx.diagnostics);
        BusConfig bus;
        bus.where = r.where();
        bus.name = read_name(r, "bus");
        const auto kind = r.choice("kind", {"sim", "socketcan"}, true);
        if (kind == "sim") {
            bus.kind = BusConfig::Kind::Sim;
            if (auto seed = r.integer("seed")) bus.seed = static_cast<std::uint64_t>(*seed);
            if (auto speed = r.number("speed")) {
                if (*speed < 0 || *speed > 1000)
                    r.error(*t->get("speed"), "'speed' must be between 0 (as fast as possible) and 1000");
                else
                    bus.speed = *speed;
            }
        } else if (kind == "socketcan") {
            bus.kind = BusConfig::Kind::SocketCan;
            bus.interface = r.string("interface", true).value_or("");
            for (const auto& d : r.one_or_more_strings("dbc").value_or(std::vector<std::string>{})) {
                bus.dbc.push_back(ctx.resolve(d));
                if (!std::filesystem::exists(bus.dbc.back()))
                    r.error(*t->get("dbc"),
                            fmt::format("{}: DBC file '{}' does not exist", r.what(), bus.dbc.back().string()));
            }
            bus.fd = r.boolean("fd").value_or(false);
            bus.transmit = r.boolean("transmit").value_or(false);
            bus.j1939 = r.boolean("j1939").value_or(false);
        }
        if (!bus.name.empty()) names.add(bus.name, bus.where);
        r.finish();
        p.buses.push_back(std::move(bus));
    }
}

void read_devices(TomlReader& top, Project& p, const LoadContext& ctx) {
    UniqueNames names("device", ctx);
    for (const toml::table* t : top.tables("device")) {
        TomlReader r(*t, "[[device]]", ctx.file, ctx.diagnostics);
        DeviceConfig dev;
        dev.where = r.where();
        dev.name = read_name(r, "device");
        const auto kind = r.choice("kind", {"modbus-tcp", "modbus-rtu"}, true);
        if (kind == "modbus-tcp") {
            dev.kind = DeviceConfig::Kind::ModbusTcp;
            dev.host = r.string("host", true).value_or("");
            dev.port = static_cast<int>(r.integer("port").value_or(502));
        } else if (kind == "modbus-rtu") {
            dev.kind = DeviceConfig::Kind::ModbusRtu;
            dev.serial = r.string("serial", true).value_or("");
            dev.baud = static_cast<int>(r.integer("baud").value_or(19200));
        }
        dev.unit_id = static_cast<int>(r.integer("unit").value_or(1));
        if (dev.unit_id < 0 || dev.unit_id > 247) r.error(*t->get("unit"), "'unit' must be 0..247");
        if (!dev.name.empty()) names.add(dev.name, dev.where);
        r.finish();
        p.devices.push_back(std::move(dev));
    }
}

}  // namespace fovea::runtime::detail
