#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "runtime/detail/toml_reader.h"
#include "runtime/project.h"

namespace fovea::runtime {

using detail::TomlReader;
using models::Diagnostics;

std::string_view to_string(AlarmKind k) {
    switch (k) {
        case AlarmKind::HiHi: return "hihi";
        case AlarmKind::Hi: return "hi";
        case AlarmKind::Lo: return "lo";
        case AlarmKind::LoLo: return "lolo";
        case AlarmKind::RateOfChange: return "rate";
        case AlarmKind::Deviation: return "deviation";
        case AlarmKind::State: return "state";
        case AlarmKind::Stale: return "stale";
    }
    return "invalid";
}

std::string_view to_string(AlarmPriority p) {
    switch (p) {
        case AlarmPriority::Critical: return "critical";
        case AlarmPriority::High: return "high";
        case AlarmPriority::Medium: return "medium";
        case AlarmPriority::Low: return "low";
    }
    return "invalid";
}

namespace {

// Everything a table-reading function needs: the file, where errors go.
struct Context {
    std::string file;
    std::filesystem::path dir;
    Diagnostics& diagnostics;

    std::filesystem::path resolve(const std::string& path) const {
        std::filesystem::path p(path);
        return p.is_absolute() ? p : (dir / p).lexically_normal();
    }
};

// Names must be unique within their kind; the second one is the error, pointing back
// at the first.
class UniqueNames {
public:
    UniqueNames(std::string kind, Context& ctx) : kind_(std::move(kind)), ctx_(ctx) {}
    void add(const std::string& name, const Location& where) {
        const auto [it, inserted] = seen_.emplace(name, where);
        if (!inserted)
            ctx_.diagnostics.error(where.file, where.line, where.column,
                                   fmt::format("{} '{}' is defined twice (first at line {})", kind_, name,
                                               it->second.line));
    }

private:
    std::string kind_;
    Context& ctx_;
    std::map<std::string, Location> seen_;
};

bool valid_name(const std::string& name) {
    if (name.empty()) return false;
    for (char c : name)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-')) return false;
    return true;
}

std::string read_name(TomlReader& r, const char* kind) {
    auto name = r.string("name", true);
    if (!name) return {};
    if (!valid_name(*name))
        r.error_here(fmt::format("{} name \"{}\" may use only letters, digits, '_', '.' and '-'", kind, *name));
    r.rename(fmt::format("[[{}]] '{}'", kind, *name));
    return *name;
}

void read_project_table(const toml::table& root, Project& p, Context& ctx) {
    TomlReader top(root, "the project file", ctx.file, ctx.diagnostics);
    if (const toml::table* t = top.table("project")) {
        TomlReader r(*t, "[project]", ctx.file, ctx.diagnostics);
        p.name = r.string("name").value_or("");
        p.description = r.string("description").value_or("");
        if (auto h = r.duration("history")) {
            if (*h <= 0) r.error(*t->get("history"), "'history' in [project] must be longer than zero");
            else p.history_ns = *h;
        }
        if (auto f = r.number("stale_factor")) {
            if (*f < 1.0) r.error(*t->get("stale_factor"), "'stale_factor' in [project] must be at least 1");
            else p.stale_factor = *f;
        }
        if (auto m = r.string("model")) p.model = ctx.resolve(*m);
        r.finish();
    }

    UniqueNames bus_names("bus", ctx);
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
                if (*speed < 0 || *speed > 1000) r.error(*t->get("speed"), "'speed' must be between 0 (as fast "
                                                                          "as possible) and 1000");
                else bus.speed = *speed;
            }
        } else if (kind == "socketcan") {
            bus.kind = BusConfig::Kind::SocketCan;
            bus.interface = r.string("interface", true).value_or("");
            for (const auto& d : r.one_or_more_strings("dbc").value_or(std::vector<std::string>{}))
                bus.dbc.push_back(ctx.resolve(d));
            bus.fd = r.boolean("fd").value_or(false);
            bus.transmit = r.boolean("transmit").value_or(false);
            bus.j1939 = r.boolean("j1939").value_or(false);
        }
        if (!bus.name.empty()) bus_names.add(bus.name, bus.where);
        r.finish();
        p.buses.push_back(std::move(bus));
    }

    UniqueNames device_names("device", ctx);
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
        if (!dev.name.empty()) device_names.add(dev.name, dev.where);
        r.finish();
        p.devices.push_back(std::move(dev));
    }

    UniqueNames signal_names("signal", ctx);
    for (const toml::table* t : top.tables("signal")) {
        TomlReader r(*t, "[[signal]]", ctx.file, ctx.diagnostics);
        SignalConfig s;
        s.where = r.where();
        s.name = read_name(r, "signal");
        s.unit = r.string("unit");
        s.min = r.number("min");
        s.max = r.number("max");
        s.period_ns = r.duration("period");
        s.description = r.string("description");
        if (s.min && s.max && *s.min > *s.max)
            r.error_here(fmt::format("{}: 'min' ({}) is above 'max' ({})", r.what(), *s.min, *s.max));
        if (!s.name.empty()) signal_names.add(s.name, s.where);
        r.finish();
        p.signals.push_back(std::move(s));
    }

    UniqueNames alarm_names("alarm", ctx);
    for (const toml::table* t : top.tables("alarm")) {
        TomlReader r(*t, "[[alarm]]", ctx.file, ctx.diagnostics);
        AlarmConfig a;
        a.where = r.where();
        a.name = read_name(r, "alarm");
        static const std::map<std::string, AlarmKind, std::less<>> kKinds{
            {"hihi", AlarmKind::HiHi}, {"hi", AlarmKind::Hi},       {"lo", AlarmKind::Lo},
            {"lolo", AlarmKind::LoLo}, {"rate", AlarmKind::RateOfChange}, {"deviation", AlarmKind::Deviation},
            {"state", AlarmKind::State}, {"stale", AlarmKind::Stale}};
        if (auto k = r.choice("kind", {"hihi", "hi", "lo", "lolo", "rate", "deviation", "state", "stale"}, true))
            a.kind = kKinds.at(*k);
        a.signals = r.one_or_more_strings("signal", true).value_or(std::vector<std::string>{});
        if (a.kind == AlarmKind::Deviation && !a.signals.empty() && a.signals.size() < 3)
            r.error_here(fmt::format("{}: a deviation alarm needs at least three redundant signals, got {}",
                                     r.what(), a.signals.size()));
        if (a.kind != AlarmKind::Deviation && a.signals.size() > 1)
            r.error_here(fmt::format("{}: kind \"{}\" watches one signal, got {}", r.what(),
                                     to_string(a.kind), a.signals.size()));
        if (a.kind != AlarmKind::Stale) a.limit = r.number("limit", true).value_or(0.0);
        a.deadband = r.number("deadband").value_or(0.0);
        if (a.deadband < 0) r.error(*t->get("deadband"), "'deadband' must not be negative");
        a.on_delay_ns = r.duration("on_delay").value_or(0);
        a.off_delay_ns = r.duration("off_delay").value_or(0);
        a.realarm_ns = r.duration("realarm").value_or(0);
        static const std::map<std::string, AlarmPriority, std::less<>> kPriorities{
            {"critical", AlarmPriority::Critical}, {"high", AlarmPriority::High},
            {"medium", AlarmPriority::Medium}, {"low", AlarmPriority::Low}};
        if (auto pr = r.choice("priority", {"critical", "high", "medium", "low"})) a.priority = kPriorities.at(*pr);
        a.message = r.string("message").value_or("");
        if (!a.name.empty()) alarm_names.add(a.name, a.where);
        r.finish();
        p.alarms.push_back(std::move(a));
    }

    UniqueNames anchor_names("anchor", ctx);
    for (const toml::table* t : top.tables("anchor")) {
        TomlReader r(*t, "[[anchor]]", ctx.file, ctx.diagnostics);
        AnchorConfig a;
        a.where = r.where();
        a.name = read_name(r, "anchor");
        if (auto xyz = r.numbers("position", 3)) a.position = {(*xyz)[0], (*xyz)[1], (*xyz)[2]};
        else if (!t->get("position")) r.error_here(fmt::format("{} needs 'position' = [x, y, z]", r.what()));
        if (!a.name.empty()) anchor_names.add(a.name, a.where);
        r.finish();
        p.anchors.push_back(std::move(a));
    }

    UniqueNames group_names("group", ctx);
    for (const toml::table* t : top.tables("group")) {
        TomlReader r(*t, "[[group]]", ctx.file, ctx.diagnostics);
        GroupConfig g;
        g.where = r.where();
        g.name = read_name(r, "group");
        g.caption = r.string("caption").value_or(g.name);
        g.signals = r.one_or_more_strings("signals", true).value_or(std::vector<std::string>{});
        if (t->get("signals") && g.signals.empty()) r.error(*t->get("signals"), "'signals' must not be empty");
        g.anchor = r.string("anchor").value_or("");
        g.levels = r.strings("levels").value_or(std::vector<std::string>{});
        if (!g.name.empty()) group_names.add(g.name, g.where);
        r.finish();
        p.groups.push_back(std::move(g));
    }
    top.finish();

    // Groups name anchors of this same file, so that reference is checked here.
    std::map<std::string, bool, std::less<>> anchors;
    for (const auto& a : p.anchors) anchors[a.name] = true;
    for (const auto& g : p.groups)
        if (!g.anchor.empty() && !anchors.contains(g.anchor))
            ctx.diagnostics.error(g.where.file, g.where.line, g.where.column,
                                  fmt::format("[[group]] '{}' is anchored to '{}', which no [[anchor]] defines",
                                              g.name, g.anchor));
    if (p.model && !std::filesystem::exists(*p.model))
        ctx.diagnostics.error(ctx.file, 0, 0, fmt::format("the 3D model '{}' does not exist", p.model->string()));
    for (const auto& b : p.buses)
        for (const auto& d : b.dbc)
            if (!std::filesystem::exists(d))
                ctx.diagnostics.error(b.where.file, b.where.line, b.where.column,
                                      fmt::format("[[bus]] '{}': DBC file '{}' does not exist", b.name, d.string()));
}

}  // namespace

models::Expected<Project, Diagnostics> load_project(const std::filesystem::path& file) {
    Diagnostics diagnostics;
    const std::string shown = file.string();
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        diagnostics.error(shown, 0, 0, std::filesystem::exists(file) ? "cannot read the file" : "no such file");
        return models::unexpected(std::move(diagnostics));
    }
    std::stringstream content;
    content << in.rdbuf();
    const std::string text = content.str();

    toml::table root;
    try {
        root = toml::parse(text, shown);
    } catch (const toml::parse_error& e) {
        const auto& where = e.source().begin;
        diagnostics.error(shown, static_cast<int>(where.line), static_cast<int>(where.column),
                          std::string(e.description()));
        return models::unexpected(std::move(diagnostics));
    }

    Project project;
    project.file = file;
    project.dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
    Context ctx{shown, project.dir, diagnostics};
    read_project_table(root, project, ctx);
    if (diagnostics.has_errors()) return models::unexpected(std::move(diagnostics));
    return project;
}

}  // namespace fovea::runtime
