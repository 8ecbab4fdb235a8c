#include "runtime/authoring/instrument_choice.h"

#include <algorithm>
#include <cmath>

namespace fovea::runtime::authoring {

namespace display = models::display;
using display::Kind;
using display::Level;

namespace {

Level level(Kind kind, bool per_source = false) {
    return Level{kind, per_source, display::Options{}};
}

Level value_led(bool per_source) {
    Level l = level(Kind::Led, per_source);
    l.options.led = display::LedMode::Value;
    return l;
}

std::vector<Level> discrete_levels(std::span<const SignalNature> signals) {
    const bool all_two_state = std::all_of(signals.begin(), signals.end(),
                                           [](const SignalNature& s) { return s.two_state(); });
    if (signals.size() == 1) {
        const SignalNature& s = signals.front();
        if (s.labels.empty()) return {value_led(false)};
        std::vector<Level> out{s.two_state() ? value_led(false) : level(Kind::Led)};
        Level text = level(Kind::Text);
        text.options.intervals = label_intervals(s.labels);
        if (text.options.intervals.size() > 1 || !s.two_state()) out.push_back(std::move(text));
        return out;
    }
    // Several states: their collective LED, then one LED (or number) each; texts would
    // need one table per signal, and a level's options are shared by its instruments.
    if (signals.size() > kMaxSideBySide) return {level(Kind::Led)};
    if (all_two_state) return {level(Kind::Led), value_led(true)};
    Level numbers = level(Kind::Numeric, true);
    numbers.options.decimals = 0;
    return {level(Kind::Led), std::move(numbers)};
}

}  // namespace

std::vector<display::Interval> label_intervals(std::vector<std::pair<double, std::string>> labels) {
    std::stable_sort(labels.begin(), labels.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    labels.erase(std::unique(labels.begin(), labels.end(),
                             [](const auto& a, const auto& b) { return a.first == b.first; }),
                 labels.end());
    std::vector<display::Interval> out;
    for (std::size_t i = 0; i < labels.size(); ++i) {
        display::Interval interval;
        interval.text = labels[i].second;
        if (i + 1 < labels.size()) interval.below = (labels[i].first + labels[i + 1].first) / 2.0;
        out.push_back(std::move(interval));
    }
    return out;
}

std::vector<Level> choose_levels(std::span<const SignalNature> signals) {
    if (signals.empty()) return display::default_levels(1);
    const bool all_discrete = std::all_of(signals.begin(), signals.end(),
                                          [](const SignalNature& s) { return s.discrete(); });
    if (all_discrete) return discrete_levels(signals);
    if (signals.size() == 1) return display::default_levels(1);
    const bool one_unit = std::all_of(signals.begin(), signals.end(), [&](const SignalNature& s) {
        return s.unit == signals.front().unit;
    });
    if (one_unit) {
        std::vector<Level> out = display::default_levels(signals.size());
        if (signals.size() > kMaxSideBySide) out.pop_back();  // the bars side by side
        return out;
    }
    if (signals.size() > kMaxTraced) return {level(Kind::Led), level(Kind::Numeric)};
    if (signals.size() > kMaxSideBySide) return {level(Kind::Led), level(Kind::Trace)};
    return {level(Kind::Led), level(Kind::Numeric, true), level(Kind::Trace)};
}

void set_chosen_levels(display::GroupConfig& group, std::span<const SignalNature> signals,
                       models::Location where) {
    group.levels.clear();
    group.lod.clear();
    for (auto& level : choose_levels(signals)) {
        group.levels.emplace_back(display::level_name(level));
        group.lod.push_back({where, std::move(level)});
    }
}

}  // namespace fovea::runtime::authoring
