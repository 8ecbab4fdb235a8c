#include "runtime/alarms/rule.h"

#include <fmt/format.h>

namespace fovea::runtime::alarms {

bool SuppressCondition::holds(double v) const {
    using Op = runtime::SignalCondition::Op;
    switch (op) {
        case Op::Less:
            return v < value;
        case Op::LessEqual:
            return v <= value;
        case Op::Greater:
            return v > value;
        case Op::GreaterEqual:
            return v >= value;
        case Op::Equal:
            return v == value;
        case Op::NotEqual:
            return v != value;
    }
    return false;
}

models::Expected<std::vector<Rule>, models::Diagnostics> compile_rules(
    const std::vector<runtime::AlarmConfig>& alarms, const models::SignalRegistry& registry) {
    models::Diagnostics diagnostics;
    std::vector<Rule> rules;
    rules.reserve(alarms.size());
    for (const auto& a : alarms) {
        Rule r;
        r.name = a.name;
        r.kind = a.kind;
        for (const auto& name : a.signals) {
            if (auto id = registry.find(name))
                r.signals.push_back(*id);
            else
                diagnostics.error(
                    a.where.file, a.where.line, a.where.column,
                    fmt::format("[[alarm]] '{}' names signal '{}', which no bus, device or "
                                "[[signal]] defines",
                                a.name, name));
        }
        for (const auto& c : a.suppress_when) {
            const auto id = registry.find(c.signal);
            if (!id) {
                diagnostics.error(
                    c.where.file, c.where.line, c.where.column,
                    fmt::format("[[alarm]] '{}' is suppressed by signal '{}', which no bus, "
                                "device or [[signal]] defines",
                                a.name, c.signal));
                continue;
            }
            r.suppress_when.push_back({*id, c.op, c.value});
        }
        r.limit = a.limit;
        r.deadband = a.deadband;
        r.bit = a.bit.value_or(-1);
        r.direction = a.direction;
        r.rate_window_ns = a.rate_window_ns;
        r.on_delay_ns = a.on_delay_ns;
        r.off_delay_ns = a.off_delay_ns;
        r.realarm_ns = a.realarm_ns;
        r.priority = a.priority;
        r.message = a.message;
        r.suppress_hold_ns = a.suppress_hold_ns;
        r.starts_out_of_service = a.out_of_service;
        rules.push_back(std::move(r));
    }
    if (diagnostics.has_errors()) return models::unexpected(std::move(diagnostics));
    return rules;
}

}  // namespace fovea::runtime::alarms
