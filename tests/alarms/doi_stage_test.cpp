// The DOI stage following edit mode's groups (issue #20 item 5, SessionView::set_groups):
// a group posted while the session runs has its alarm DOI from the next step on, at
// once rather than rising from zero, and the groups it kept keep theirs.

#include "runtime/doi/doi_stage.h"

#include <gtest/gtest.h>

#include "runtime/alarms/alarm_engine.h"

namespace fovea::runtime::doi {
namespace {

constexpr std::int64_t kMs = 1'000'000;

models::display::GroupConfig group(std::string name, std::vector<std::string> signals) {
    models::display::GroupConfig g;
    g.name = std::move(name);
    g.signals = std::move(signals);
    return g;
}

class DoiStageGroups : public ::testing::Test {
  protected:
    void SetUp() override {
        ASSERT_TRUE(registry_.add({.name = "temp"}));
        ASSERT_TRUE(registry_.add({.name = "speed"}));
        alarms::AlarmConfig hi;
        hi.name = "High";
        hi.kind = alarms::AlarmKind::Hi;
        hi.signals = {"temp"};
        hi.limit = 100;
        hi.priority = models::AlarmPriority::Critical;
        auto created = alarms::AlarmEngine::create({hi}, {}, 3.0, registry_);
        ASSERT_TRUE(created);
        alarms_ = std::move(*created);
    }
    // `temp` at `value` (the alarm raised above 100) and one engine tick at `t`.
    void step(DoiStage& stage, std::int64_t t, double value) {
        const models::Sample s{t, value, 0, {}};
        alarms_->on_samples(std::span(&s, 1));
        stage.on_samples(std::span(&s, 1));
        alarms_->on_time(t);
        stage.on_time(t);
    }

    models::SignalRegistry registry_;
    std::unique_ptr<alarms::AlarmEngine> alarms_;
};

TEST_F(DoiStageGroups, APostedGroupHasItsAlarmDoiFromTheNextStepOn) {
    DoiStage stage({}, {group("speed", {"speed"})}, registry_, *alarms_);
    step(stage, 0, 150.0);
    ASSERT_EQ(stage.snapshot()->groups.size(), 1u);
    EXPECT_EQ(stage.snapshot()->groups[0], 0.0f) << "no group shows the alarmed signal yet";

    stage.set_groups({group("speed", {"speed"}), group("engine", {"temp"})});
    EXPECT_EQ(stage.snapshot()->groups.size(), 1u) << "taken at the next step";
    step(stage, 20 * kMs, 150.0);
    const auto after = stage.snapshot();
    ASSERT_EQ(after->groups.size(), 2u);
    EXPECT_EQ(after->groups[0], 0.0f);
    EXPECT_FLOAT_EQ(after->groups[1], 1.0f) << "an unacknowledged critical alarm, at once";
    EXPECT_FLOAT_EQ(after->group_alarms[1], 1.0f);
    EXPECT_FLOAT_EQ(after->signals[0], 1.0f);

    // Removed again (an undo): the stage follows, and the same post twice rebuilds once.
    stage.set_groups({group("speed", {"speed"})});
    step(stage, 40 * kMs, 150.0);
    EXPECT_EQ(stage.snapshot()->groups.size(), 1u);
    const float settled = stage.engine().groups()[0];
    step(stage, 60 * kMs, 150.0);
    EXPECT_EQ(stage.engine().groups()[0], settled);
    EXPECT_EQ(stage.snapshot()->t_ns, 60 * kMs);
}

TEST_F(DoiStageGroups, AGroupOfUnknownSignalsIsKeptWithNoneOfThem) {
    DoiStage stage({}, {}, registry_, *alarms_);
    stage.set_groups({group("ghost", {"no_such_signal"}), group("engine", {"temp"})});
    step(stage, 0, 150.0);
    ASSERT_EQ(stage.snapshot()->groups.size(), 2u) << "indices stay those of the project";
    EXPECT_EQ(stage.snapshot()->groups[0], 0.0f);
    EXPECT_FLOAT_EQ(stage.snapshot()->groups[1], 1.0f);
}

}  // namespace
}  // namespace fovea::runtime::doi
