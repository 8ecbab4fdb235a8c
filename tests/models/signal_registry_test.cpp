#include "models/signal_registry.h"

#include <gtest/gtest.h>

#include "models/process_model.h"

namespace fovea::models {
namespace {

TEST(SignalRegistry, AssignsDenseIdsInOrder) {
    SignalRegistry r;
    EXPECT_EQ(*r.add({.name = "a"}), 0u);
    EXPECT_EQ(*r.add({.name = "b", .unit = "V"}), 1u);
    EXPECT_EQ(r.size(), 2u);
    EXPECT_EQ(r.find("b"), 1u);
    EXPECT_EQ(r.info(1).unit, "V");
    EXPECT_FALSE(r.find("c"));
}

TEST(SignalRegistry, RefusesDuplicateAndEmptyNames) {
    SignalRegistry r;
    ASSERT_TRUE(r.add({.name = "coolant_temp"}));
    const auto dup = r.add({.name = "coolant_temp"});
    ASSERT_FALSE(dup);
    EXPECT_EQ(dup.error().message, "signal 'coolant_temp' is defined twice");
    EXPECT_FALSE(r.add({.name = ""}));
    EXPECT_EQ(r.size(), 1u);
}

TEST(Quality, FormatsSeverityAndReason) {
    EXPECT_EQ(format_quality(Quality::good()), "good");
    EXPECT_EQ(format_quality(Quality::uncertain(QualityReason::Stale)), "uncertain/stale");
    EXPECT_EQ(format_quality(Quality::bad(QualityReason::NoCommunication)), "bad/no_communication");
}

TEST(ProcessModel, CapacityFollowsExpectedPeriod) {
    HistoryPolicy p;
    p.duration_ns = 10'000'000'000;                                          // 10 s
    EXPECT_EQ(p.capacity_for({.expected_period_ns = 10'000'000}), 1024u);    // 1001 -> min
    EXPECT_EQ(p.capacity_for({.expected_period_ns = 1'000'000}), 10001u);    // 1 kHz for 10 s
    EXPECT_EQ(p.capacity_for({.expected_period_ns = 0}), p.event_capacity);  // event driven
}

TEST(ProcessModel, RefusesOutOfOrderAndUnknownSignals) {
    SignalRegistry r;
    ASSERT_TRUE(r.add({.name = "x", .expected_period_ns = 1'000'000}));
    ProcessModel m(r, HistoryPolicy{});
    EXPECT_EQ(m.append({100, 1.0, 0, Quality::good()}), ProcessModel::Append::Ok);
    EXPECT_EQ(m.append({100, 2.0, 0, Quality::good()}),
              ProcessModel::Append::Ok);  // equal time is fine
    EXPECT_EQ(m.append({99, 3.0, 0, Quality::good()}), ProcessModel::Append::OutOfOrder);
    EXPECT_EQ(m.append({200, 4.0, 5, Quality::good()}), ProcessModel::Append::UnknownSignal);
    EXPECT_EQ(m.history(0).written(), 2u);
    EXPECT_EQ(m.latest(0)->value, 2.0);
}

TEST(ProcessModel, StalenessDegradesGoodButNeverHidesBad) {
    SignalRegistry r;
    ASSERT_TRUE(r.add({.name = "x"}));
    ASSERT_TRUE(r.add({.name = "y"}));
    ProcessModel m(r, HistoryPolicy{});
    EXPECT_EQ(m.current_quality(0), Quality::uncertain(QualityReason::Stale));  // never heard from
    m.append({1, 1.0, 0, Quality::good()});
    m.append({1, 1.0, 1, Quality::bad(QualityReason::SensorFailure)});
    EXPECT_EQ(m.current_quality(0), Quality::good());
    m.set_stale(0, true);
    m.set_stale(1, true);
    EXPECT_EQ(m.current_quality(0), Quality::uncertain(QualityReason::Stale));
    EXPECT_EQ(m.current_quality(1), Quality::bad(QualityReason::SensorFailure));
}

}  // namespace
}  // namespace fovea::models
