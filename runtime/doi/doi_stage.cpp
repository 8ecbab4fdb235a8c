#include "runtime/doi/doi_stage.h"

namespace fovea::runtime::doi {

namespace {

std::vector<GroupInfo> groups_of(const std::vector<models::display::GroupConfig>& configs,
                                 const models::SignalRegistry& registry) {
    std::vector<GroupInfo> groups;
    for (const auto& g : configs) {
        GroupInfo info{g.name, {}, g.valid};
        for (const auto& name : g.signals)
            if (auto id = registry.find(name)) info.signals.push_back(*id);
        groups.push_back(std::move(info));
    }
    return groups;
}

}  // namespace

DoiStage::DoiStage(const DoiSettings& settings,
                   const std::vector<models::display::GroupConfig>& groups,
                   const models::SignalRegistry& registry, const alarms::AlarmEngine& alarms,
                   std::int64_t period_ns)
    : alarms_(alarms),
      engine_(settings, registry.size(), groups_of(groups, registry), alarms.rules()),
      period_ns_(period_ns > 0 ? period_ns : 20'000'000),
      focus_(std::make_shared<const FocusInput>()),
      snapshot_(engine_.make_snapshot()) {}

void DoiStage::on_time(std::int64_t t_ns) {
    if (started_ && t_ns < next_step_) return;
    started_ = true;
    next_step_ = (t_ns / period_ns_ + 1) * period_ns_;
    const auto focus = focus_.load();
    engine_.step(t_ns, alarms_.views(), alarms_.kpis().flood(), *focus);
    snapshot_.store(engine_.make_snapshot());
}

struct DoiStage::State {
    DoiEngine engine;  // the smoothed values, targets and newest values it steps from
    bool started;
    std::int64_t next_step;
    std::shared_ptr<const DoiSnapshot> snapshot;
};

std::shared_ptr<const DoiStage::State> DoiStage::save_state() const {
    return std::make_shared<const State>(State{engine_, started_, next_step_, snapshot_.load()});
}

void DoiStage::restore_state(const State& state) {
    engine_ = state.engine;
    started_ = state.started;
    next_step_ = state.next_step;
    snapshot_.store(state.snapshot);
}

}  // namespace fovea::runtime::doi
