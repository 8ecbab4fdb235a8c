#include "runtime/doi/doi_engine.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fovea::runtime::doi {

using alarms::AlarmState;
using models::AlarmPriority;

namespace {

double priority_weight(models::AlarmPriority p) {
    switch (p) {
        case models::AlarmPriority::Critical:
            return 1.0;
        case models::AlarmPriority::High:
            return 0.9;
        case models::AlarmPriority::Medium:
            return 0.8;
        case models::AlarmPriority::Low:
            return 0.7;
        case models::AlarmPriority::None:
            return 0.0;
    }
    return 0.7;
}

double state_level(AlarmState s, const DoiSettings& d) {
    switch (s) {
        case AlarmState::Unacknowledged:
            return d.unacknowledged;
        case AlarmState::ReturnedUnacknowledged:
            return d.returned_unacknowledged;
        case AlarmState::Acknowledged:
            return d.acknowledged;
        default:
            return 0.0;  // normal, and hidden alarms: the operator asked not to be told
    }
}

}  // namespace

DoiEngine::DoiEngine(const DoiSettings& settings, std::size_t signal_count,
                     std::vector<GroupInfo> groups, const std::vector<alarms::Rule>& rules)
    : settings_(settings),
      groups_(std::move(groups)),
      groups_of_signal_(signal_count),
      alarm_(signal_count, 0.0f),
      pin_(signal_count, 0.0f),
      spatial_(groups_.size(), 0.0f),
      latest_(signal_count, std::numeric_limits<double>::quiet_NaN()),
      signal_target_(signal_count, 0.0f),
      group_target_(groups_.size(), 0.0f),
      group_alarm_(groups_.size(), 0.0f),
      signal_doi_(signal_count, 0.0f),
      group_doi_(groups_.size(), 0.0f) {
    for (const auto& r : rules) {
        rule_signals_.push_back(r.signal_ids);
        rule_priority_.push_back(r.priority);
    }
    for (std::uint32_t g = 0; g < groups_.size(); ++g)
        for (models::SignalId s : groups_[g].signals)
            if (s < signal_count) groups_of_signal_[s].push_back(g);
}

float DoiEngine::alarm_interest(const alarms::AlarmView& v, models::AlarmPriority priority,
                                std::int64_t t_ns, bool flood, const DoiSettings& d) {
    double level = state_level(v.state, d);
    if (v.state == AlarmState::Normal && d.fade_ns > 0) {
        // Fading after return to normal, from the level the alarm had before.
        const double age = static_cast<double>(t_ns - v.since_ns) / static_cast<double>(d.fade_ns);
        level = state_level(v.previous_state, d) * std::clamp(1.0 - age, 0.0, 1.0);
    }
    if (level <= 0.0) return 0.0f;
    if (flood)
        return v.first_out
                   ? 1.0f
                   : static_cast<float>(level * priority_weight(priority) * d.flood_attenuation);
    return static_cast<float>(level * priority_weight(priority));
}

void DoiEngine::observe(std::span<const models::Sample> samples) {
    for (const models::Sample& s : samples)
        if (s.signal < latest_.size()) latest_[s.signal] = s.value;
}

void DoiEngine::step(std::int64_t t_ns, std::span<const alarms::AlarmView> alarms, bool flood,
                     const FocusInput& focus) {
    std::fill(alarm_.begin(), alarm_.end(), 0.0f);
    std::fill(pin_.begin(), pin_.end(), 0.0f);
    for (std::size_t r = 0; r < alarms.size() && r < rule_signals_.size(); ++r) {
        const float a = alarm_interest(alarms[r], rule_priority_[r], t_ns, flood, settings_);
        if (a <= 0.0f) continue;
        for (models::SignalId s : rule_signals_[r])
            if (s < alarm_.size()) alarm_[s] = std::max(alarm_[s], a);
    }
    for (std::size_t i = 0; i < focus.pinned.size(); ++i)
        if (const models::SignalId s = focus.pinned[i]; s < pin_.size())
            pin_[s] = std::max(pin_[s], pin_weight(focus, i));

    // Spatial interest of each group: the lens around the pointer, the focus region
    // (region_weight at its centre).
    const bool has_region =
        settings_.region != DoiSettings::Region::None && focus.viewport_width > 0;
    const layouts::FocusArea region{
        layouts::focus_point(settings_.region == DoiSettings::Region::Centre
                                 ? layouts::FocusPlace::Centre
                                 : layouts::FocusPlace::GoldenCut,
                             {focus.viewport_width, focus.viewport_height}),
        0.0f, static_cast<float>(settings_.region_radius_px)};
    for (std::size_t g = 0; g < groups_.size(); ++g) {
        float spatial = lens_interest(focus, settings_, g);
        if (has_region && g < focus.groups.size() && focus.groups[g].visible) {
            const auto& r = focus.groups[g];
            spatial =
                std::max(spatial, static_cast<float>(settings_.region_weight) *
                                      layouts::interest(region, {r.x, r.y, r.width, r.height}));
        }
        spatial_[g] = spatial;
    }

    for (std::size_t s = 0; s < signal_target_.size(); ++s) {
        float target = std::max(alarm_[s], pin_[s]);
        for (std::uint32_t g : groups_of_signal_[s]) target = std::max(target, spatial_[g]);
        signal_target_[s] = target;
    }
    for (std::size_t g = 0; g < groups_.size(); ++g) {
        float alarm = 0.0f;
        const models::display::ValidRange& valid = groups_[g].valid;
        for (models::SignalId s : groups_[g].signals) {
            if (s >= alarm_.size()) continue;
            alarm = std::max(alarm, alarm_[s]);
            // NaN (no value yet) is outside no range.
            if (valid.bounded() && (latest_[s] < valid.min || latest_[s] > valid.max))
                alarm = std::max(alarm, static_cast<float>(settings_.out_of_valid_range));
        }
        float target = std::max(spatial_[g], alarm);
        target = std::max(target, pinned_interest(groups_[g].signals, focus));
        group_alarm_[g] = alarm;
        group_target_[g] = target;
    }

    const double dt_s = stepped_ ? static_cast<double>(t_ns - last_t_) * 1e-9 : 0.0;
    if (!stepped_ || t_ns > last_t_) {
        smooth(signal_doi_, signal_target_, dt_s);
        smooth(group_doi_, group_target_, dt_s);
        stepped_ = true;
        last_t_ = t_ns;
    }
    ++sequence_;
}

void DoiEngine::smooth(std::vector<float>& value, const std::vector<float>& target,
                       double dt_s) const {
    if (dt_s <= 0.0) return;
    const double rise_s = static_cast<double>(settings_.rise_ns) * 1e-9;
    const double fall_s = static_cast<double>(settings_.fall_ns) * 1e-9;
    const double rise = rise_s > 0 ? 1.0 - std::exp(-dt_s / rise_s) : 1.0;
    const double fall = fall_s > 0 ? 1.0 - std::exp(-dt_s / fall_s) : 1.0;
    const double max_step = settings_.max_rate * dt_s;
    for (std::size_t i = 0; i < value.size(); ++i) {
        const double current = value[i], goal = target[i];
        double step = (goal - current) * (goal > current ? rise : fall);
        step = std::clamp(step, -max_step, max_step);
        double next = current + step;
        // Land exactly instead of approaching forever (1/1000 is below what any display shows).
        if (std::abs(goal - next) < 1e-3 && std::abs(goal - current) <= max_step) next = goal;
        value[i] = static_cast<float>(std::clamp(next, 0.0, 1.0));
    }
}

std::shared_ptr<const DoiSnapshot> DoiEngine::make_snapshot() const {
    auto s = std::make_shared<DoiSnapshot>();
    s->t_ns = last_t_;
    s->sequence = sequence_;
    s->signals = signal_doi_;
    s->groups = group_doi_;
    s->group_alarms = group_alarm_;
    return s;
}

}  // namespace fovea::runtime::doi
