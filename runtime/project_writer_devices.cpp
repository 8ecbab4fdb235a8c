// The writer's [[device]] (Modbus register maps) and [alarms] / [[alarm]] sections; the
// keys and defaults are those of project_devices.cpp and project_alarms.cpp.

#include <fmt/format.h>

#include "runtime/detail/project_writer_sections.h"

namespace fovea::runtime::detail {

namespace {

namespace modbus = adapters::modbus;

void write_link(TomlWriter& w, const modbus::LinkConfig& link) {
    const modbus::LinkConfig defaults;
    if (link.transport == modbus::Transport::Tcp) {
        w.set("kind", toml_string("modbus-tcp"));
        w.set("host", toml_string(link.host));
        w.set_integer("port", link.port, defaults.port);
        w.set_duration("connect_timeout", link.connect_timeout_ns, defaults.connect_timeout_ns);
        return;
    }
    w.set("kind", toml_string("modbus-rtu"));
    w.set("serial", toml_string(link.serial));
    w.set_integer("baud", link.baud, defaults.baud);
    if (link.parity != defaults.parity)
        w.set("parity", toml_string(link.parity == 'N'   ? "none"
                                    : link.parity == 'O' ? "odd"
                                                         : "even"));
    w.set_integer("data_bits", link.data_bits, defaults.data_bits);
    w.set_integer("stop_bits", link.stop_bits, defaults.stop_bits);
}

void write_device_settings(TomlWriter& w, const modbus::DeviceConfig& d) {
    const modbus::DeviceConfig defaults;
    w.set_integer("unit", d.unit_id, defaults.unit_id);
    w.set_duration("response_timeout", d.response_timeout_ns, defaults.response_timeout_ns);
    w.set_duration("byte_timeout", d.byte_timeout_ns, defaults.byte_timeout_ns);
    w.set_integer("uncertain_after", d.uncertain_after, defaults.uncertain_after);
    w.set_integer("bad_after", d.bad_after, defaults.bad_after);
    w.set_duration("backoff_min", d.backoff_min_ns, defaults.backoff_min_ns);
    w.set_duration("backoff_max", d.backoff_max_ns, defaults.backoff_max_ns);
    w.set_integer("max_registers", d.max_registers, defaults.max_registers);
    w.set_integer("max_bits", d.max_bits, defaults.max_bits);
    w.set_integer("max_gap", d.max_gap, defaults.max_gap);
    if (!d.write_log.empty()) w.set("write_log", w.path(d.write_log));
}

void write_register(TomlWriter& w, const modbus::RegisterEntry& reg) {
    const modbus::PointConfig& p = reg.point;
    const modbus::PointConfig defaults;
    w.array_table("device.poll.register");
    w.set("signal", toml_string(p.signal));
    if (p.table != defaults.table) w.set("table", toml_string(modbus::to_string(p.table)));
    const auto default_type =
        modbus::is_bit_table(p.table) ? modbus::DataType::Bool : modbus::DataType::UInt16;
    if (p.type != default_type) w.set("type", toml_string(modbus::to_string(p.type)));
    w.set("address", toml_integer(p.address));
    if (p.type == modbus::DataType::Bit && p.bit != defaults.bit) w.set("bit", toml_integer(p.bit));
    w.set_integer("count", reg.count, 1);
    if (p.word_order != defaults.word_order) w.set("word_order", toml_string("little"));
    if (p.byte_order != defaults.byte_order) w.set("byte_order", toml_string("little"));
    w.set_number("scale", p.scale, defaults.scale);
    w.set_number("offset", p.offset, defaults.offset);
    if (!reg.unit.empty()) w.set("unit", toml_string(reg.unit));
    if (!reg.description.empty()) w.set("description", toml_string(reg.description));
    if (!p.labels.empty()) {
        TomlInline labels;
        for (const auto& l : p.labels) labels.set(fmt::format("{}", l.value), toml_string(l.label));
        w.set("enum", labels.value());
    }
    if (p.writable) w.set("writable", toml_bool(true));
}

std::string condition_text(const alarms::SignalCondition& c) {
    return fmt::format("{} {} {}", c.signal, alarms::to_string(c.op), c.value);
}

void write_alarm_settings(TomlWriter& w, const alarms::AlarmSettings& s) {
    const alarms::AlarmSettings defaults;
    if (s == defaults) return;
    w.table("alarms");
    if (s.shelving_file) w.set("shelving_file", w.path(*s.shelving_file));
    w.set_duration("max_shelve", s.max_shelve_ns, defaults.max_shelve_ns);
    w.set_duration("kpi_window", s.kpi_window_ns, defaults.kpi_window_ns);
    w.set_integer("flood_start", s.flood_start, defaults.flood_start);
    w.set_integer("flood_end", s.flood_end, defaults.flood_end);
    w.set_integer("chatter_count", s.chatter_count, defaults.chatter_count);
    w.set_duration("chatter_window", s.chatter_window_ns, defaults.chatter_window_ns);
    w.set_duration("standing_after", s.standing_after_ns, defaults.standing_after_ns);
}

void write_alarm(TomlWriter& w, const alarms::AlarmConfig& a) {
    using alarms::AlarmKind;
    const alarms::AlarmConfig defaults;
    w.array_table("alarm");
    w.set("name", toml_string(a.name));
    w.set("kind", toml_string(alarms::to_string(a.kind)));
    w.set("signal", a.signals.size() == 1 && a.kind != AlarmKind::Deviation
                        ? toml_string(a.signals.front())
                        : toml_strings(a.signals));
    const bool has_limit = a.kind == AlarmKind::HiHi || a.kind == AlarmKind::Hi ||
                           a.kind == AlarmKind::Lo || a.kind == AlarmKind::LoLo ||
                           a.kind == AlarmKind::RateOfChange || a.kind == AlarmKind::Deviation;
    if (has_limit) {
        w.set("limit", toml_number(a.limit));
        w.set_number("deadband", a.deadband, defaults.deadband);
    }
    if (a.kind == AlarmKind::RateOfChange) {
        if (a.direction != defaults.direction)
            w.set("direction", toml_string(alarms::to_string(a.direction)));
        w.set_duration("window", a.rate_window_ns, defaults.rate_window_ns);
    }
    if (a.kind == AlarmKind::State) {
        if (a.bit)
            w.set("bit", toml_integer(*a.bit));
        else
            w.set("limit", toml_number(a.limit));
    }
    w.set_duration("on_delay", a.on_delay_ns, 0);
    w.set_duration("off_delay", a.off_delay_ns, 0);
    w.set_duration("realarm", a.realarm_ns, 0);
    if (a.priority != defaults.priority)
        w.set("priority", toml_string(models::to_string(a.priority)));
    if (!a.message.empty()) w.set("message", toml_string(a.message));
    if (!a.suppress_when.empty()) {
        std::vector<std::string> conditions;
        for (const auto& c : a.suppress_when) conditions.push_back(condition_text(c));
        w.set("suppress_when", toml_strings(conditions));
        // Read only beside suppress_when (project_alarms.cpp).
        w.set_duration("suppress_hold", a.suppress_hold_ns, 0);
    }
    if (a.out_of_service) w.set("out_of_service", toml_bool(true));
}

}  // namespace

void write_devices(TomlWriter& w, const Project& p) {
    for (const auto& dev : p.devices) {
        w.array_table("device");
        w.set("name", toml_string(dev.device.name));
        write_link(w, dev.link);
        write_device_settings(w, dev.device);
        for (const auto& poll : dev.polls) {
            w.array_table("device.poll");
            if (!poll.name.empty()) w.set("name", toml_string(poll.name));
            w.set("period", toml_duration(poll.period_ns));
            for (const auto& reg : poll.registers) write_register(w, reg);
        }
    }
}

void write_alarms(TomlWriter& w, const Project& p) {
    write_alarm_settings(w, p.alarm_settings);
    for (const auto& a : p.alarms) write_alarm(w, a);
}

}  // namespace fovea::runtime::detail
