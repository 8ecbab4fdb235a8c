#include "runtime/app/board/board_inputs.h"

#include <algorithm>
#include <limits>

namespace fovea::runtime::app::board {

BoardInputs::BoardInputs(const BoardContent& content) : content_(content) {
    fit();
}

void BoardInputs::fit() {
    sources_.resize(content_.groups.size());
    histories_.resize(content_.groups.size());
    for (std::size_t g = 0; g < content_.groups.size(); ++g) {
        sources_[g].resize(content_.groups[g].signals.size());
        histories_[g].resize(content_.groups[g].signals.size());
    }
}

void BoardInputs::gather(const models::ProcessModel& model, const alarms::AlarmSnapshot* alarms,
                         std::span<const alarms::Rule> rules, std::int64_t now_ns,
                         std::span<const std::int64_t> history_ns) {
    now_ns_ = now_ns;
    fit();  // groups may have been added, removed or given other signals since
    alarm_by_signal_.assign(model.size(), models::AlarmPriority::None);
    unacknowledged_by_signal_.assign(model.size(), 0);
    if (alarms) {
        const std::size_t n = std::min(alarms->alarms.size(), rules.size());
        for (std::size_t a = 0; a < n; ++a) {
            const auto state = alarms->alarms[a].state;
            const bool shown = state == alarms::AlarmState::Unacknowledged ||
                               state == alarms::AlarmState::Acknowledged ||
                               state == alarms::AlarmState::ReturnedUnacknowledged;
            if (!shown) continue;
            const models::AlarmPriority priority = rules[a].priority;
            const bool unack = state != alarms::AlarmState::Acknowledged;
            // A deviation alarm is about the one sensor that left the others: mark that one.
            const models::SignalId deciding = alarms->alarms[a].signal;
            const bool only_deciding =
                rules[a].kind == alarms::AlarmKind::Deviation && deciding < model.size();
            const std::span<const models::SignalId> marked =
                only_deciding ? std::span<const models::SignalId>(&deciding, 1)
                              : std::span(rules[a].signal_ids);
            for (models::SignalId s : marked) {
                if (s >= model.size()) continue;
                alarm_by_signal_[s] = std::max(alarm_by_signal_[s], priority);
                if (unack) unacknowledged_by_signal_[s] = 1;
            }
        }
    }
    history_read_ns_.resize(content_.groups.size());
    for (std::size_t g = 0; g < content_.groups.size(); ++g) {
        const auto& group = content_.groups[g];
        for (std::size_t i = 0; i < group.signals.size(); ++i) {
            const models::SignalId id = group.signals[i];
            auto& in = sources_[g][i];
            const auto latest = model.latest(id);
            in.value = latest ? latest->value : std::numeric_limits<double>::quiet_NaN();
            in.quality = model.current_quality(id);
            in.alarm = alarm_by_signal_[id];
            in.unacknowledged = unacknowledged_by_signal_[id] != 0;
        }
        // A window that no level on screen draws is not copied: most groups of a large
        // board show LEDs and numerics, whose histories were copied for nothing.
        read_history(model, g, g < history_ns.size() ? history_ns[g] : group.history_ns);
    }
}

void BoardInputs::widen_history(const models::ProcessModel& model, std::size_t group,
                                std::int64_t history_ns) {
    if (group < history_read_ns_.size() && history_ns > history_read_ns_[group])
        read_history(model, group, history_ns);
}

void BoardInputs::read_history(const models::ProcessModel& model, std::size_t g,
                               std::int64_t history_ns) {
    const auto& group = content_.groups[g];
    for (std::size_t i = 0; i < group.signals.size(); ++i) {
        auto& history = histories_[g][i];
        if (history_ns > 0)
            model.history(group.signals[i]).read_window(now_ns_ - history_ns, now_ns_, history);
        else
            history.clear();
        sources_[g][i].history = history;
    }
    history_read_ns_[g] = history_ns;
}

instruments::FrameInput BoardInputs::frame(std::size_t group) const {
    return {now_ns_, sources_[group]};
}

models::AlarmPriority BoardInputs::group_alarm(std::size_t group) const {
    auto worst = models::AlarmPriority::None;
    for (const auto& s : sources_[group]) worst = std::max(worst, s.alarm);
    return worst;
}

}  // namespace fovea::runtime::app::board
