#pragma once
// Which instruments show a group, from what its signals are (issue #20, item 1; thesis
// 7.2, figure 7.5 for the default trees):
//   - two-state signals (1 bit) as an LED that is on when the value is 1, value-table
//     signals as text (one interval per table entry), behind an LED for the group;
//   - one numeric signal:      led -> numeric -> bar;
//   - several numeric signals: led -> numeric -> multibar -> bars when they share a unit,
//     led -> numerics -> trace when their units differ (one mean of different units
//     means nothing, and a trace gives each signal its own scale);
//   - a group that mixes both kinds is drawn as numeric (a state is a bar from 0 to 1);
//   - one instrument per signal side by side only up to kMaxSideBySide signals, and a
//     trace only up to kMaxTraced (wider than a screen is no level of detail).
// Used for DBC messages (dbc_project.h) and meant for every other source of signals
// that knows this much about them (Modbus coils and enum registers, sample logs).
// Thread contract: pure functions, any thread.

#include <span>
#include <string>
#include <utility>
#include <vector>

#include "models/display/group_config.h"
#include "models/display/levels.h"

namespace fovea::runtime::authoring {

inline constexpr std::size_t kMaxSideBySide = 8;
inline constexpr std::size_t kMaxTraced = 24;

struct SignalNature {
    int bits = 0;  // width of the raw value; 0 when not known (a float register, a log column)
    std::vector<std::pair<double, std::string>> labels;  // physical value -> text, any order
    std::string unit;

    bool two_state() const { return bits == 1; }
    bool discrete() const { return two_state() || !labels.empty(); }
};

// The level-of-detail tree, coarse to fine; never empty (an empty span gets the default
// tree of one signal).
std::vector<models::display::Level> choose_levels(std::span<const SignalNature> signals);

// `group`'s tree (level names and LOD) replaced by choose_levels(signals), every level
// located at `where` (the group's place in its file; none for a generated group).
void set_chosen_levels(models::display::GroupConfig& group, std::span<const SignalNature> signals,
                       models::Location where = {});

// A text instrument's intervals for a value table: each value's text up to half way to
// the next value, the last one open ended. Duplicate values keep their first text.
std::vector<models::display::Interval> label_intervals(
    std::vector<std::pair<double, std::string>> labels);

}  // namespace fovea::runtime::authoring
