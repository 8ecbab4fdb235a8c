// The alarm engine's state as a copyable value, for engine checkpoints
// (runtime/checkpoint.h): everything its further journal and snapshots depend on.

#include "runtime/alarms/alarm_engine.h"

namespace fovea::runtime::alarms {

struct AlarmEngine::State {
    std::vector<RuleState> states;  // ISA-18.2 status, armed timers, rate history, shelving
    std::vector<AlarmView> views;
    std::vector<detail::SignalState> signals;
    std::priority_queue<Timer, std::vector<Timer>, std::greater<>> timers;
    KpiTracker kpi;
    std::vector<ShelvedRecord> restored;  // shelving from the file, applied at the start
    bool started;
    std::int64_t now;
    bool dirty;
    std::uint64_t sequence;
    std::uint64_t commands_applied, commands_rejected, shelving_errors;
    std::string last_rejection, last_shelving_error;
    std::shared_ptr<const AlarmSnapshot> snapshot;
};

std::shared_ptr<const AlarmEngine::State> AlarmEngine::save_state() const {
    return std::make_shared<const State>(
        State{states_, views_, signals_, timers_, kpi_, restored_, started_, now_, dirty_,
              sequence_, commands_applied_, commands_rejected_, shelving_errors_, last_rejection_,
              last_shelving_error_, snapshot_.load()});
}

void AlarmEngine::restore_state(const State& state) {
    states_ = state.states;
    views_ = state.views;
    signals_ = state.signals;
    timers_ = state.timers;
    kpi_ = state.kpi;
    kpi_events_.clear();
    restored_ = state.restored;
    started_ = state.started;
    now_ = state.now;
    dirty_ = state.dirty;
    sequence_ = state.sequence;
    commands_applied_ = state.commands_applied;
    commands_rejected_ = state.commands_rejected;
    shelving_errors_ = state.shelving_errors;
    last_rejection_ = state.last_rejection;
    last_shelving_error_ = state.last_shelving_error;
    // The snapshot as it was (same sequence), not a new one: the window's "changed?" checks
    // see the state they saw on the straight replay.
    snapshot_.store(state.snapshot);
}

}  // namespace fovea::runtime::alarms
