#pragma once
// Degree of interest (DOI) per signal and per instrument group, in [0, 1], after the
// thesis' doi() (chapter 1, eq. 1.1) and its process-monitoring use (chapter 7.3.3):
// interest is raised implicitly by undesired process states (alarms) and explicitly
// by the operator (a magic lens around the pointer, a fixed focus region such as the
// screen centre or the golden-section point, pins from the signal list).
//
// Sources, each in [0, 1], combined with max (a fuzzy OR, as for composite brushes):
//  - alarm: by state (unacknowledged > returned-unacknowledged > acknowledged, then a
//    linear fade over `fade` after return to normal; hidden alarms give nothing)
//    times a priority weight (critical 1, high 0.9, medium 0.8, low 0.7); during a
//    flood the first-out alarm gets 1 and every other alarm is attenuated, so the
//    root cause stands out;
//  - lens: 1 within lens_inner of the group's screen rectangle, falling smoothly to 0
//    at lens_radius (layouts/focus.h);
//  - region: region_weight at the region's centre, falling smoothly to 0 at
//    region_radius;
//  - valid range: out_of_valid_range for a group while the newest value of one of its
//    signals lies outside the group's valid range (7.3.3: "if an unwanted state occurs,
//    e.g., a value exceeds a predefined range, the instrument's degree of interest is
//    increased automatically"; 7.4), without an [[alarm]] of its own;
//  - pin: 1 for a pinned signal (and the groups that show it).
// (Lens and pins are defined once, in focus_interest.h; ScreenDoi shows them at once.)
// A signal takes its own alarm and pin interest and the spatial interest of every
// group that shows it; a group takes its own spatial interest and the alarm and pin
// interest of its signals. The result is smoothed in time (exponential approach,
// `rise` and `fall` time constants) and rate-limited (max_rate per second), so focus
// moves calmly even in a flood.
//
// Pure and deterministic: time, alarm states and pointer are passed in; no clock, no
// globals. Thread contract: one thread at a time (DoiStage runs it on the engine thread).

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "models/sample.h"
#include "runtime/alarms/rule.h"
#include "runtime/alarms/snapshot.h"
#include "runtime/doi/doi_settings.h"
#include "runtime/doi/focus_interest.h"
#include "runtime/doi/snapshot.h"

namespace fovea::runtime::doi {

class DoiEngine {
  public:
    DoiEngine(const DoiSettings& settings, std::size_t signal_count, std::vector<GroupInfo> groups,
              const std::vector<alarms::Rule>& rules);

    // The newest value of each signal, for the groups' valid ranges.
    void observe(std::span<const models::Sample> samples);
    // Targets from the inputs at data time t, then one smoothing step from the last call.
    void step(std::int64_t t_ns, std::span<const alarms::AlarmView> alarms, bool flood,
              const FocusInput& focus);

    std::span<const float> signals() const { return signal_doi_; }
    std::span<const float> groups() const { return group_doi_; }
    std::span<const float> signal_targets() const { return signal_target_; }
    std::span<const float> group_targets() const { return group_target_; }
    // The implicit part of each group's target (its alarms and its valid range,
    // unsmoothed): the board never shows a group below the level this calls for,
    // whatever the lens, focus region or pins do.
    std::span<const float> group_alarms() const { return group_alarm_; }
    const std::vector<GroupInfo>& group_info() const { return groups_; }
    std::shared_ptr<const DoiSnapshot> make_snapshot() const;

    // A checkpoint file's (runtime/checkpoint_file.cpp): what step() and observe() change,
    // read into an engine built from the same settings, groups and rules (the rest).
    template <class Archive>
    void serialize(Archive& ar, unsigned) {
        ar& latest_& signal_target_& group_target_& group_alarm_& signal_doi_& group_doi_& stepped_&
            last_t_& sequence_;
    }

    // The sources, exposed for tests and for the GUI's legends.
    static float alarm_interest(const alarms::AlarmView& view, models::AlarmPriority priority,
                                std::int64_t t_ns, bool flood, const DoiSettings& settings);

  private:
    void smooth(std::vector<float>& value, const std::vector<float>& target, double dt_s) const;

    DoiSettings settings_;
    std::vector<GroupInfo> groups_;
    std::vector<std::vector<models::SignalId>> rule_signals_;
    std::vector<models::AlarmPriority> rule_priority_;
    std::vector<std::vector<std::uint32_t>> groups_of_signal_;
    std::vector<float> alarm_, pin_, spatial_;  // scratch: per signal, per signal, per group
    std::vector<double> latest_;                // newest value per signal; NaN: none yet
    std::vector<float> signal_target_, group_target_, group_alarm_, signal_doi_, group_doi_;
    bool stepped_ = false;
    std::int64_t last_t_ = 0;
    std::uint64_t sequence_ = 0;
};

}  // namespace fovea::runtime::doi
