#include "runtime/alarms/rule.h"

#include <fmt/format.h>

namespace fovea::runtime::alarms {

models::Expected<std::vector<Rule>, models::Diagnostics> compile_rules(
    const std::vector<AlarmConfig>& alarms, const models::SignalRegistry& registry) {
    models::Diagnostics diagnostics;
    std::vector<Rule> rules;
    rules.reserve(alarms.size());
    for (const auto& a : alarms) {
        Rule r;
        static_cast<AlarmConfig&>(r) = a;
        for (const auto& name : a.signals) {
            if (auto id = registry.find(name))
                r.signal_ids.push_back(*id);
            else
                diagnostics.error(a.where,
                                  fmt::format("[[alarm]] '{}' names signal '{}', which no bus, "
                                              "device or [[signal]] defines",
                                              a.name, name));
        }
        for (const auto& c : a.suppress_when) {
            const auto id = registry.find(c.signal);
            if (!id) {
                diagnostics.error(c.where,
                                  fmt::format("[[alarm]] '{}' is suppressed by signal '{}', which "
                                              "no bus, device or [[signal]] defines",
                                              a.name, c.signal));
                continue;
            }
            r.suppressors.push_back({*id, c});
        }
        rules.push_back(std::move(r));
    }
    if (diagnostics.has_errors()) return models::unexpected(std::move(diagnostics));
    return rules;
}

}  // namespace fovea::runtime::alarms
