// Two groups merged (edit mode's drag of a group onto another): the merged group's
// labels, unit, scale range and valid range cover the signals of both
// (runtime/authoring/group_merge.h).

#include "runtime/authoring/group_merge.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

namespace fovea::runtime::authoring {
namespace {

using models::display::GroupConfig;

constexpr double kInf = std::numeric_limits<double>::infinity();

class GroupMerge : public ::testing::Test {
  protected:
    void SetUp() override {
        for (models::SignalInfo info : {models::SignalInfo{"a_temp", "degC", -40, 150},
                                        models::SignalInfo{"b_temp", "degC", 0, 200},
                                        models::SignalInfo{"volts", "V", 0, 16}})
            ASSERT_TRUE(registry_.add(info));
    }
    static GroupConfig group(std::string name, std::vector<std::string> signals,
                             std::vector<std::string> labels = {}) {
        GroupConfig g;
        g.name = std::move(name);
        g.signals = std::move(signals);
        g.labels = std::move(labels);
        return g;
    }
    static bool has_level(const GroupConfig& g, const std::string& kind) {
        return std::find(g.levels.begin(), g.levels.end(), kind) != g.levels.end();
    }
    Project project_;
    models::SignalRegistry registry_;
};

TEST_F(GroupMerge, ALabelAlreadyShownIsReplacedByTheSignalsName) {
    GroupConfig target = group("front", {"a_temp"}, {"temp"});
    merge_group_into(target, group("rear", {"b_temp", "a_temp"}, {"temp", "again"}), project_,
                     registry_);
    EXPECT_EQ(target.signals, (std::vector<std::string>{"a_temp", "b_temp"}))
        << "a signal the target shows already is not added twice";
    EXPECT_EQ(target.labels, (std::vector<std::string>{"temp", "b_temp"}));
}

TEST_F(GroupMerge, OneUnitIsKeptAndTheScaleRangeCoversEverySignal) {
    GroupConfig target = group("front", {"a_temp"});
    target.unit = "degC";
    target.min = 0.0;
    target.max = 120.0;
    merge_group_into(target, group("rear", {"b_temp"}), project_, registry_);
    EXPECT_EQ(target.unit, "degC");
    EXPECT_EQ(target.min, 0.0) << "the target's own min, b_temp's 0 is no lower";
    EXPECT_EQ(target.max, 200.0) << "b_temp's range reaches 200";
    EXPECT_TRUE(has_level(target, "multibar")) << "one unit: bars side by side";
}

TEST_F(GroupMerge, DifferentUnitsDropTheOverrideAndAreTraced) {
    GroupConfig target = group("engine", {"a_temp"});
    target.unit = "degC";
    GroupConfig from = group("battery", {"volts"});
    from.min = -1.0;
    merge_group_into(target, from, project_, registry_);
    EXPECT_FALSE(target.unit) << "each signal shows its own unit";
    EXPECT_EQ(target.min, -40.0) << "a_temp's own -40 is below the battery's -1";
    EXPECT_FALSE(target.max) << "neither group overrode max: each signal keeps its own";
    EXPECT_TRUE(has_level(target, "trace")) << "item 1's choice for different units";
}

TEST_F(GroupMerge, WithoutOverridesEachSignalKeepsItsOwnScale) {
    GroupConfig target = group("front", {"a_temp"});
    merge_group_into(target, group("rear", {"b_temp"}), project_, registry_);
    EXPECT_FALSE(target.unit);
    EXPECT_FALSE(target.min);
    EXPECT_FALSE(target.max);
}

TEST_F(GroupMerge, TheValidRangeIsTheUnion) {
    GroupConfig target = group("front", {"a_temp"});
    target.valid = {10.0, 100.0, "out of the engine's range"};
    GroupConfig from = group("rear", {"b_temp"});
    from.valid = {0.0, 50.0, "out of the rear's range"};
    merge_group_into(target, from, project_, registry_);
    EXPECT_EQ(target.valid.min, 0.0);
    EXPECT_EQ(target.valid.max, 100.0);
    EXPECT_EQ(target.valid.message, "out of the engine's range");

    GroupConfig unbounded = group("any", {"volts"});
    merge_group_into(target, unbounded, project_, registry_);
    EXPECT_EQ(target.valid.min, -kInf);
    EXPECT_EQ(target.valid.max, kInf);
    EXPECT_FALSE(target.valid.bounded());
    EXPECT_TRUE(target.valid.message.empty());
}

}  // namespace
}  // namespace fovea::runtime::authoring
