#pragma once
// Runs the DOI engine on the engine thread, every `period` of data time, from the
// alarm engine's current state and the newest FocusInput the GUI posted, and
// publishes each result as an immutable snapshot. Add it to the engine after the
// alarm engine, so each step sees the alarms as of that tick.
//
// Because it steps on data time, a replay gives the same DOI curve at any speed; while
// a replay is paused no ticks arrive and the DOI holds still (a GUI that wants its lens
// to follow the pointer then can step its own DoiEngine on wall time).
// Edit mode changes the project's groups while the session runs (issue #20): set_groups()
// posts the edited list, and the next step rebuilds the DOI engine on it, so a group
// added, merged or edited has its alarm and valid-range DOI at once. The rebuilt engine
// starts at its targets (no smoothing from zero: the board would dip on every edit),
// and its valid ranges see each signal again from its next sample.
// Thread contract: on_time() on the engine thread; set_focus(), set_groups() and
// snapshot() from any thread (a pointer swap under a short lock; nothing is computed
// while it is held).

#include <cstdint>
#include <memory>

#include "models/display/group_config.h"
#include "models/signal_registry.h"
#include "runtime/alarms/alarm_engine.h"
#include "runtime/doi/doi_engine.h"
#include "runtime/doi/doi_settings.h"
#include "runtime/engine.h"
#include "runtime/snapshot_slot.h"

namespace fovea::runtime::doi {

class DoiStage final : public runtime::EngineObserver {
  public:
    // The project's [doi] and [[group]]s (signals resolved by name; unknown names are
    // skipped, the session reports them); `period_ns` is a multiple of the engine tick.
    DoiStage(const DoiSettings& settings, const std::vector<models::display::GroupConfig>& groups,
             const models::SignalRegistry& registry, const alarms::AlarmEngine& alarms,
             std::int64_t period_ns = 20'000'000);

    void on_samples(std::span<const models::Sample> samples) override {
        state_.engine.observe(samples);
    }
    void on_time(std::int64_t t_ns) override;

    void set_focus(std::shared_ptr<const FocusInput> focus) { focus_.store(std::move(focus)); }
    // The groups the stage follows from its next step on, their signals resolved by name
    // as the constructor resolves them.
    void set_groups(const std::vector<models::display::GroupConfig>& groups);
    std::shared_ptr<const DoiSnapshot> snapshot() const { return snapshot_.load(); }
    const DoiEngine& engine() const { return state_.engine; }  // engine thread
    std::int64_t period_ns() const { return period_ns_; }
    // The smoothing state and the next step's time, kept in one struct (State) so a
    // checkpoint (runtime/checkpoint.h) copies it whole; with it the snapshot as published.
    // Engine thread; restore_state() on a stage of the same groups that has not stepped.
    // The focus the GUI posted is not state: the restoring stage keeps its own.
    struct Saved;
    std::shared_ptr<const Saved> save_state() const;
    void restore_state(const Saved& saved);

  private:
    // The stage's mutable state, in one struct: a checkpoint copies it whole.
    struct State {
        DoiEngine engine;  // the smoothed values, targets and newest values it steps from
        bool started = false;
        std::int64_t next_step = 0;
        // The posted groups `engine` runs on (null: the project's, as constructed).
        std::shared_ptr<const std::vector<GroupInfo>> groups;
        // A checkpoint file's (runtime/checkpoint_file.cpp): the engine's state and the next
        // step; a file keeps only states on the project's own groups (`groups` null).
        template <class Archive>
        void serialize(Archive& ar, unsigned) {
            ar& engine& started& next_step;
        }
    };

    // Engine thread: `engine` rebuilt on the groups posted last, if they are new.
    void follow_groups(std::int64_t t_ns);

    const DoiSettings settings_;
    const models::SignalRegistry& registry_;
    const alarms::AlarmEngine& alarms_;
    const std::int64_t period_ns_;
    State state_;  // engine thread
    runtime::SnapshotSlot<FocusInput> focus_;
    runtime::SnapshotSlot<std::vector<GroupInfo>> groups_;  // posted by set_groups()
    runtime::SnapshotSlot<DoiSnapshot> snapshot_;
};

struct DoiStage::Saved {
    State state;
    std::shared_ptr<const DoiSnapshot> snapshot;  // as published
};

}  // namespace fovea::runtime::doi
