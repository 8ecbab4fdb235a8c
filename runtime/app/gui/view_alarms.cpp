#include "runtime/app/gui/view_alarms.h"

#include <algorithm>

namespace fovea::runtime::app::gui {

bool ViewAlarm::more_important_than(const ViewAlarm& other) const {
    if (priority != other.priority) return priority > other.priority;
    return priority != models::AlarmPriority::None && since_ns < other.since_ns;
}

namespace {

bool shows_any(const std::vector<models::SignalId>& shown,
               std::span<const models::SignalId> marked) {
    return std::any_of(marked.begin(), marked.end(), [&](models::SignalId s) {
        return std::find(shown.begin(), shown.end(), s) != shown.end();
    });
}

}  // namespace

std::vector<ViewAlarm> view_alarms(std::span<const std::vector<models::SignalId>> view_signals,
                                   const alarms::AlarmSnapshot* alarms,
                                   std::span<const alarms::Rule> rules) {
    std::vector<ViewAlarm> held(view_signals.size());
    if (!alarms) return held;
    const std::size_t n = std::min(alarms->alarms.size(), rules.size());
    for (std::size_t a = 0; a < n; ++a) {
        const alarms::AlarmView& alarm = alarms->alarms[a];
        if (alarm.state != alarms::AlarmState::Unacknowledged &&
            alarm.state != alarms::AlarmState::ReturnedUnacknowledged)
            continue;
        const bool only_deciding =
            rules[a].kind == alarms::AlarmKind::Deviation && alarm.signal != models::kInvalidSignal;
        const std::span<const models::SignalId> marked =
            only_deciding ? std::span<const models::SignalId>(&alarm.signal, 1)
                          : std::span<const models::SignalId>(rules[a].signal_ids);
        const ViewAlarm candidate{rules[a].priority, alarm.since_ns};
        for (std::size_t v = 0; v < view_signals.size(); ++v)
            if (shows_any(view_signals[v], marked) && candidate.more_important_than(held[v]))
                held[v] = candidate;
    }
    return held;
}

std::optional<std::size_t> most_important_view(std::span<const ViewAlarm> alarms) {
    std::optional<std::size_t> best;
    for (std::size_t v = 0; v < alarms.size(); ++v)
        if (alarms[v].priority != models::AlarmPriority::None &&
            (!best || alarms[v].more_important_than(alarms[*best])))
            best = v;
    return best;
}

}  // namespace fovea::runtime::app::gui
