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
    : settings_(settings),
      registry_(registry),
      alarms_(alarms),
      period_ns_(period_ns > 0 ? period_ns : 20'000'000),
      state_{.engine =
                 DoiEngine(settings, registry.size(), groups_of(groups, registry), alarms.rules())},
      focus_(std::make_shared<const FocusInput>()),
      snapshot_(state_.engine.make_snapshot()) {}

void DoiStage::set_groups(const std::vector<models::display::GroupConfig>& groups) {
    groups_.store(std::make_shared<const std::vector<GroupInfo>>(groups_of(groups, registry_)));
}

void DoiStage::follow_groups(std::int64_t t_ns) {
    auto posted = groups_.load();
    if (!posted || posted == state_.groups) return;
    state_.engine = DoiEngine(settings_, registry_.size(), *posted, alarms_.rules());
    state_.groups = std::move(posted);
    // One step an hour of data time before `t_ns` (which smooths nothing), so the step at
    // `t_ns` smooths over that hour and lands on the targets: the rebuilt groups show the
    // DOI they have now, not a rise from zero.
    constexpr std::int64_t kHourNs = 3'600'000'000'000;
    state_.engine.step(t_ns - kHourNs, alarms_.views(), alarms_.kpis().flood(), *focus_.load());
}

void DoiStage::on_time(std::int64_t t_ns) {
    if (state_.started && t_ns < state_.next_step) return;
    follow_groups(t_ns);
    state_.started = true;
    state_.next_step = (t_ns / period_ns_ + 1) * period_ns_;
    const auto focus = focus_.load();
    state_.engine.step(t_ns, alarms_.views(), alarms_.kpis().flood(), *focus);
    snapshot_.store(state_.engine.make_snapshot());
}

std::shared_ptr<const DoiStage::Saved> DoiStage::save_state() const {
    return std::make_shared<const Saved>(Saved{state_, snapshot_.load()});
}

void DoiStage::restore_state(const Saved& saved) {
    state_ = saved.state;
    snapshot_.store(saved.snapshot);
}

}  // namespace fovea::runtime::doi
