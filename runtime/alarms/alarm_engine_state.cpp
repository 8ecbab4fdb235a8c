// The alarm engine's state as a copyable value, for engine checkpoints
// (runtime/checkpoint.h): everything its further journal and snapshots depend on, which
// the engine keeps in one struct, so saving is one copy and restoring one assignment.

#include "runtime/alarms/alarm_engine.h"

namespace fovea::runtime::alarms {

std::shared_ptr<const AlarmEngine::Saved> AlarmEngine::save_state() const {
    return std::make_shared<const Saved>(Saved{state_, snapshot_.load()});
}

void AlarmEngine::restore_state(const Saved& saved) {
    state_ = saved.state;
    kpi_events_.clear();
    // The snapshot as it was (same sequence), not a new one: the window's "changed?" checks
    // see the state they saw on the straight replay.
    snapshot_.store(saved.snapshot);
}

}  // namespace fovea::runtime::alarms
