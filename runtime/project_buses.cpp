// [[bus]]: CAN buses, simulators and Sparkplug B brokers. ([[device]] is read in
// project_devices.cpp.)

#include <fmt/format.h>

#include "adapters/sparkplug/connection.h"
#include "adapters/sparkplug/topic.h"

#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

namespace {
// `dbc`: one path or an array of them, relative to the project file; each must exist.
void read_dbc_paths(TomlReader& r, const toml::table& t, const LoadContext& ctx, BusConfig& bus) {
    for (const auto& d : r.one_or_more_strings("dbc").value_or(std::vector<std::string>{})) {
        const auto path = ctx.resolve(*t.get("dbc"), "dbc", d);
        if (!path) continue;
        bus.dbc.push_back(*path);
        if (const std::string why = file_problem(bus.dbc.back()); !why.empty())
            r.error(*t.get("dbc"),
                    fmt::format("{}: DBC file '{}' {}", r.what(), bus.dbc.back().string(), why));
    }
}
// A path that must name an existing file.
std::filesystem::path read_file_path(TomlReader& r, const toml::table& t, const LoadContext& ctx,
                                     std::string_view key) {
    const auto value = r.string(key);
    if (!value) return {};
    const auto path = ctx.resolve(*t.get(key), key, *value);
    if (!path) return {};
    if (!is_file(*path))
        r.error(*t.get(key),
                fmt::format("{}: '{}' names no file ('{}')", r.what(), key, path->string()));
    return *path;
}

// kind = "sparkplug": a control room's subscription to one Sparkplug B group.
SparkplugBusConfig read_sparkplug(TomlReader& r, const toml::table& t, const LoadContext& ctx) {
    namespace sparkplug = adapters::sparkplug;
    SparkplugBusConfig bus;
    auto& c = bus.connection;
    c.broker = r.string("broker", true).value_or("");
    if (t.get("broker") && !c.broker.empty())
        if (auto address = sparkplug::parse_broker_url(c.broker); !address)
            r.error(*t.get("broker"), fmt::format("{}: {}", r.what(), address.error()));
    bus.group = r.string("group", true).value_or("");
    if (t.get("group") && !sparkplug::valid_id(bus.group))
        r.error(
            *t.get("group"),
            fmt::format("{}: a group id is one topic level: not empty, none of / + #", r.what()));
    bus.nodes = r.strings("nodes").value_or(std::vector<std::string>{});
    for (const auto& node : bus.nodes)
        if (!sparkplug::valid_id(node))
            r.error(
                *t.get("nodes"),
                fmt::format("{}: node '{}' is not a topic level (none of / + #)", r.what(), node));
    c.username = r.string("username").value_or("");
    c.password_file = read_file_path(r, t, ctx, "password_file");
    if (!c.password_file.empty() && c.username.empty())
        r.error(*t.get("password_file"),
                fmt::format("{}: a password_file needs a username", r.what()));
    c.ca_file = read_file_path(r, t, ctx, "ca_file");
    if (!c.ca_file.empty() && !c.broker.starts_with("mqtts://"))
        r.error(*t.get("ca_file"),
                fmt::format("{}: a ca_file is for TLS: the broker must be mqtts://", r.what()));
    bus.host_id = r.string("host_id").value_or("");
    if (t.get("host_id") && !sparkplug::valid_id(bus.host_id))
        r.error(
            *t.get("host_id"),
            fmt::format("{}: a host id is one topic level: not empty, none of / + #", r.what()));
    if (r.choice("time", {"wall", "data"}) == "data") bus.time = SparkplugBusConfig::TimeBase::Data;
    if (auto keepalive = r.duration("keepalive")) {
        if (!sparkplug::valid_keepalive(*keepalive))
            r.error(*t.get("keepalive"),
                    fmt::format("{}: 'keepalive' is whole seconds from 5s to 65535s (MQTT, "
                                "libmosquitto)",
                                r.what()));
        else
            c.keepalive_ns = *keepalive;
    }
    if (auto discovery = r.duration("discovery")) {
        if (*discovery <= 0)
            r.error(*t.get("discovery"), fmt::format("{}: 'discovery' must be positive", r.what()));
        else
            bus.discovery_ns = *discovery;
    }
    return bus;
}

}  // namespace

void read_buses(TomlReader& top, Project& p, const LoadContext& ctx) {
    UniqueNames names("bus", ctx);
    for (const toml::table* t : top.tables("bus")) {
        TomlReader r(*t, "[[bus]]", ctx.file, ctx.diagnostics);
        BusConfig bus;
        bus.where = r.where();
        bus.name = read_name(r, "bus");
        const auto kind = r.choice("kind", {"sim", "socketcan", "sparkplug"}, true);
        if (kind == "sparkplug") {
            SparkplugBusConfig sparkplug = read_sparkplug(r, *t, ctx);
            sparkplug.where = bus.where;
            sparkplug.name = bus.name;
            if (!bus.name.empty()) names.add(bus.name, bus.where);
            r.finish();
            p.sparkplug_buses.push_back(std::move(sparkplug));
            continue;
        }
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
