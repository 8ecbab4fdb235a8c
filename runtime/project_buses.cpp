// [[bus]]: CAN buses and simulators. ([[device]] is read in project_devices.cpp.)

#include <fmt/format.h>

#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

namespace {
// `dbc`: one path or an array of them, relative to the project file; each must exist.
void read_dbc_paths(TomlReader& r, const toml::table& t, const LoadContext& ctx, BusConfig& bus) {
    for (const auto& d : r.one_or_more_strings("dbc").value_or(std::vector<std::string>{})) {
        bus.dbc.push_back(ctx.resolve(d));
        if (!std::filesystem::exists(bus.dbc.back()))
            r.error(*t.get("dbc"), fmt::format("{}: DBC file '{}' does not exist", r.what(),
                                               bus.dbc.back().string()));
    }
}
}  // namespace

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
            read_dbc_paths(r, *t, ctx, bus);  // default: the bundled demo DBC
            if (bus.dbc.size() > 1) r.error(*t->get("dbc"), "a simulated bus takes one DBC file");
            if (auto speed = r.number("speed")) {
                if (*speed < 0 || *speed > 1000)
                    r.error(*t->get("speed"),
                            "'speed' must be between 0 (as fast as possible) and 1000");
                else
                    bus.speed = *speed;
            }
        } else if (kind == "socketcan") {
            bus.kind = BusConfig::Kind::SocketCan;
            bus.interface = r.string("interface", true).value_or("");
            read_dbc_paths(r, *t, ctx, bus);
            bus.fd = r.boolean("fd").value_or(false);
            bus.transmit = r.boolean("transmit").value_or(false);
            bus.j1939 = r.boolean("j1939").value_or(false);
            bus.record = r.boolean("record").value_or(true);
        }
        if (!bus.name.empty()) names.add(bus.name, bus.where);
        r.finish();
        p.buses.push_back(std::move(bus));
    }
}

}  // namespace fovea::runtime::detail
