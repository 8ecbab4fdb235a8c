// [[device]] (Modbus devices), [[device.poll]] (poll groups) and
// [[device.poll.register]] (register maps). Reference: docs/project-file.md.

#include <charconv>
#include <map>

#include <fmt/format.h>

#include "adapters/modbus/register_map.h"
#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

namespace modbus = adapters::modbus;

namespace {

bool valid_signal_name(const std::string& name) {
    if (name.empty()) return false;
    for (char c : name)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-'))
            return false;
    return true;
}

// An integer key in [lo, hi]; nullopt (and an error at the value) outside.
std::optional<std::int64_t> bounded(TomlReader& r, const toml::table& t, std::string_view key,
                                    std::int64_t lo, std::int64_t hi, bool required = false) {
    auto v = r.integer(key, required);
    if (v && (*v < lo || *v > hi)) {
        r.error(*t.get(key),
                fmt::format("'{}' in {} must be {}..{}, not {}", key, r.what(), lo, hi, *v));
        return std::nullopt;
    }
    return v;
}

void read_enum(TomlReader& r, const toml::table& t, modbus::PointConfig& point) {
    const toml::table* labels = r.table("enum");
    if (!labels) return;
    for (auto&& [key, node] : *labels) {
        const std::string_view text = key.str();
        std::int64_t value = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (ec != std::errc() || end != text.data() + text.size()) {
            r.error(node,
                    fmt::format("'enum' in {} maps integers to labels; '{}' is not an integer",
                                r.what(), text));
            continue;
        }
        const auto* label = node.as_string();
        if (!label) {
            r.error(node,
                    fmt::format("'enum' in {}: the label of {} must be a string", r.what(), value));
            continue;
        }
        point.labels.push_back({value, label->get()});
    }
    if (point.labels.empty())
        r.error(*t.get("enum"), fmt::format("'enum' in {} is empty", r.what()));
}

void read_order(TomlReader& r, std::string_view key, modbus::Order& order) {
    if (auto o = r.choice(key, {"big", "little"}))
        order = *o == "big" ? modbus::Order::Big : modbus::Order::Little;
}

RegisterEntry read_register(const toml::table& t, const std::string& device,
                            const LoadContext& ctx) {
    TomlReader r(t, fmt::format("[[device.poll.register]] of '{}'", device), ctx.file,
                 ctx.diagnostics);
    RegisterEntry reg;
    reg.where = r.where();
    modbus::PointConfig& p = reg.point;
    p.signal = r.string("signal", true).value_or("");
    if (!p.signal.empty()) {
        if (!valid_signal_name(p.signal))
            r.error_here(fmt::format(
                "signal name \"{}\" may use only letters, digits, '_', '.' and '-'", p.signal));
        r.rename(fmt::format("[[device.poll.register]] '{}'", p.signal));
    }
    if (auto table = r.choice("table", {"coil", "discrete", "holding", "input"}))
        p.table = *modbus::parse_table(*table);
    p.type = modbus::is_bit_table(p.table) ? modbus::DataType::Bool : modbus::DataType::UInt16;
    if (auto type = r.choice("type", {"bool", "bit", "int16", "uint16", "int32", "uint32", "int64",
                                      "uint64", "float32", "float64"}))
        p.type = *modbus::parse_data_type(*type);
    if (auto a = bounded(r, t, "address", 0, 65535, true)) p.address = static_cast<int>(*a);
    if (auto b = bounded(r, t, "bit", 0, 15)) {
        if (p.type != modbus::DataType::Bit)
            r.error(*t.get("bit"), fmt::format("'bit' in {} needs type = \"bit\"", r.what()));
        p.bit = static_cast<std::uint8_t>(*b);
    }
    if (auto c = bounded(r, t, "count", 1, 65536)) reg.count = static_cast<int>(*c);
    read_order(r, "word_order", p.word_order);
    read_order(r, "byte_order", p.byte_order);
    p.scale = r.number("scale").value_or(1.0);
    p.offset = r.number("offset").value_or(0.0);
    reg.unit = r.string("unit").value_or("");
    reg.description = r.string("description").value_or("");
    read_enum(r, t, p);
    p.writable = r.boolean("writable").value_or(false);
    r.finish();
    return reg;
}

PollEntry read_poll(const toml::table& t, const std::string& device, const LoadContext& ctx) {
    TomlReader r(t, fmt::format("[[device.poll]] of '{}'", device), ctx.file, ctx.diagnostics);
    PollEntry poll;
    poll.where = r.where();
    poll.name = r.string("name").value_or("");
    if (!poll.name.empty())
        r.rename(fmt::format("[[device.poll]] '{}' of '{}'", poll.name, device));
    if (auto period = r.duration("period", true)) poll.period_ns = *period;
    for (const toml::table* reg : r.tables("register"))
        poll.registers.push_back(read_register(*reg, device, ctx));
    r.finish();
    return poll;
}

void read_link(TomlReader& r, const toml::table& t, modbus::LinkConfig& link) {
    const auto kind = r.choice("kind", {"modbus-tcp", "modbus-rtu"}, true);
    if (kind == "modbus-tcp") {
        link.transport = modbus::Transport::Tcp;
        link.host = r.string("host", true).value_or("");
        if (auto port = bounded(r, t, "port", 1, 65535)) link.port = static_cast<int>(*port);
        if (auto c = r.duration("connect_timeout")) link.connect_timeout_ns = *c;
    } else if (kind == "modbus-rtu") {
        link.transport = modbus::Transport::Rtu;
        link.serial = r.string("serial", true).value_or("");
        if (auto baud = bounded(r, t, "baud", 50, 4'000'000)) link.baud = static_cast<int>(*baud);
        if (auto parity = r.choice("parity", {"none", "even", "odd"}))
            link.parity = *parity == "none" ? 'N' : *parity == "even" ? 'E' : 'O';
        if (auto bits = bounded(r, t, "data_bits", 7, 8)) link.data_bits = static_cast<int>(*bits);
        if (auto bits = bounded(r, t, "stop_bits", 1, 2)) link.stop_bits = static_cast<int>(*bits);
    }
}

// A duration that must be longer than zero, reported at its value.
std::optional<std::int64_t> positive(TomlReader& r, const toml::table& t, std::string_view key) {
    auto d = r.duration(key);
    if (d && *d <= 0) {
        r.error(*t.get(key), fmt::format("'{}' in {} must be longer than zero", key, r.what()));
        return std::nullopt;
    }
    return d;
}

void read_settings(TomlReader& r, const toml::table& t, const LoadContext& ctx,
                   modbus::DeviceConfig& s) {
    if (auto u = bounded(r, t, "unit", 0, 255)) s.unit_id = static_cast<int>(*u);
    if (auto d = positive(r, t, "response_timeout")) s.response_timeout_ns = *d;
    if (auto d = positive(r, t, "byte_timeout")) s.byte_timeout_ns = *d;
    if (auto n = bounded(r, t, "uncertain_after", 1, 1'000'000))
        s.uncertain_after = static_cast<int>(*n);
    if (auto n = bounded(r, t, "bad_after", 1, 1'000'000)) s.bad_after = static_cast<int>(*n);
    if (auto d = positive(r, t, "backoff_min")) s.backoff_min_ns = *d;
    if (auto d = positive(r, t, "backoff_max")) s.backoff_max_ns = *d;
    // MODBUS Application Protocol §6.1-6.4: at most 2000 bits or 125 registers per read.
    if (auto n = bounded(r, t, "max_registers", 1, 125)) s.max_registers = static_cast<int>(*n);
    if (auto n = bounded(r, t, "max_bits", 1, 2000)) s.max_bits = static_cast<int>(*n);
    if (auto n = bounded(r, t, "max_gap", 0, 124)) s.max_gap = static_cast<int>(*n);
    if (auto path = r.string("write_log"))
        s.write_log = ctx.resolve(*t.get("write_log"), "write_log", *path).value_or("");
}

// The register map's own rules (adapters/modbus/register_map.h), located.
void check_map(const DeviceEntry& dev, const LoadContext& ctx) {
    const modbus::ExpandedDevice map = modbus::expand_device(dev);
    for (const modbus::MapProblem& problem : modbus::check_device(map.device, dev.link.transport)) {
        const Location& at = problem.point >= 0  ? map.origin[problem.poll][problem.point]->where
                             : problem.poll >= 0 ? dev.polls[problem.poll].where
                                                 : dev.where;
        ctx.error(at, fmt::format("[[device]] '{}': {}", dev.device.name, problem.message));
    }
}

// Devices on one serial port share its line settings (one thread, one libmodbus context).
void check_shared_ports(const Project& p, const LoadContext& ctx) {
    std::map<std::string, const DeviceEntry*> first;
    for (const DeviceEntry& dev : p.devices) {
        if (dev.link.transport != modbus::Transport::Rtu || dev.link.serial.empty()) continue;
        const auto [it, inserted] = first.emplace(dev.link.serial, &dev);
        const DeviceEntry& a = *it->second;
        if (inserted) continue;
        if (a.link.baud != dev.link.baud || a.link.parity != dev.link.parity ||
            a.link.data_bits != dev.link.data_bits || a.link.stop_bits != dev.link.stop_bits)
            ctx.error(
                dev.where,
                fmt::format("[[device]] '{}' shares serial port {} with '{}' (line {}) but not its "
                            "line settings: baud, parity, data_bits and stop_bits must agree",
                            dev.device.name, dev.link.serial, a.device.name, a.where.line));
        if (a.device.unit_id == dev.device.unit_id)
            ctx.error(
                dev.where,
                fmt::format(
                    "[[device]] '{}' has the same unit {} as '{}' (line {}) on serial port {}",
                    dev.device.name, dev.device.unit_id, a.device.name, a.where.line,
                    dev.link.serial));
    }
}

}  // namespace

void read_devices(TomlReader& top, Project& p, const LoadContext& ctx) {
    UniqueNames names("device", ctx);
    for (const toml::table* t : top.tables("device")) {
        TomlReader r(*t, "[[device]]", ctx.file, ctx.diagnostics);
        const std::size_t errors_before = ctx.diagnostics.error_count();
        DeviceEntry dev;
        dev.where = r.where();
        dev.device.name = read_name(r, "device");
        read_link(r, *t, dev.link);
        read_settings(r, *t, ctx, dev.device);
        for (const toml::table* poll : r.tables("poll"))
            dev.polls.push_back(read_poll(*poll, dev.device.name, ctx));
        if (!dev.device.name.empty()) names.add(dev.device.name, dev.where);
        r.finish();
        // A map that did not even parse would only repeat its errors as overlaps.
        if (ctx.diagnostics.error_count() == errors_before) check_map(dev, ctx);
        p.devices.push_back(std::move(dev));
    }
    check_shared_ports(p, ctx);
}

}  // namespace fovea::runtime::detail
