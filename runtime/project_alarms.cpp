// [[alarm]]: alarm rules (ISA-18.2). The alarm engine evaluates them.

#include <fmt/format.h>

#include "runtime/detail/project_sections.h"

namespace fovea::runtime {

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

namespace detail {

void read_alarms(TomlReader& top, Project& p, const LoadContext& ctx) {
    static const std::map<std::string, AlarmKind, std::less<>> kKinds{
        {"hihi", AlarmKind::HiHi},       {"hi", AlarmKind::Hi},
        {"lo", AlarmKind::Lo},           {"lolo", AlarmKind::LoLo},
        {"rate", AlarmKind::RateOfChange}, {"deviation", AlarmKind::Deviation},
        {"state", AlarmKind::State},     {"stale", AlarmKind::Stale}};
    static const std::map<std::string, AlarmPriority, std::less<>> kPriorities{
        {"critical", AlarmPriority::Critical}, {"high", AlarmPriority::High},
        {"medium", AlarmPriority::Medium},     {"low", AlarmPriority::Low}};

    UniqueNames names("alarm", ctx);
    for (const toml::table* t : top.tables("alarm")) {
        TomlReader r(*t, "[[alarm]]", ctx.file, ctx.diagnostics);
        AlarmConfig a;
        a.where = r.where();
        a.name = read_name(r, "alarm");
        if (auto k = r.choice("kind", {"hihi", "hi", "lo", "lolo", "rate", "deviation", "state", "stale"}, true))
            a.kind = kKinds.at(*k);
        a.signals = r.one_or_more_strings("signal", true).value_or(std::vector<std::string>{});
        if (a.kind == AlarmKind::Deviation && !a.signals.empty() && a.signals.size() < 3)
            r.error_here(fmt::format("{}: a deviation alarm needs at least three redundant signals, got {}",
                                     r.what(), a.signals.size()));
        if (a.kind != AlarmKind::Deviation && a.signals.size() > 1)
            r.error_here(fmt::format("{}: kind \"{}\" watches one signal, got {}", r.what(), to_string(a.kind),
                                     a.signals.size()));
        if (a.kind != AlarmKind::Stale) a.limit = r.number("limit", true).value_or(0.0);
        a.deadband = r.number("deadband").value_or(0.0);
        if (a.deadband < 0) r.error(*t->get("deadband"), "'deadband' must not be negative");
        a.on_delay_ns = r.duration("on_delay").value_or(0);
        a.off_delay_ns = r.duration("off_delay").value_or(0);
        a.realarm_ns = r.duration("realarm").value_or(0);
        if (auto pr = r.choice("priority", {"critical", "high", "medium", "low"})) a.priority = kPriorities.at(*pr);
        a.message = r.string("message").value_or("");
        if (!a.name.empty()) names.add(a.name, a.where);
        r.finish();
        p.alarms.push_back(std::move(a));
    }
}

}  // namespace detail
}  // namespace fovea::runtime
