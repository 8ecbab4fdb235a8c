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

}  // namespace fovea::runtime::doi
