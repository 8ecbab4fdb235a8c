#include "adapters/modbus/health.h"

#include <gtest/gtest.h>

namespace fovea::adapters::modbus {
namespace {

using models::Quality;
using models::QualityReason;

DeviceConfig thresholds(int uncertain_after, int bad_after) {
    DeviceConfig d;
    d.uncertain_after = uncertain_after;
    d.bad_after = bad_after;
    return d;
}

TEST(ModbusHealth, TimeoutsGoUncertainThenBadAndOneReplyRestoresGood) {
    const DeviceConfig d = thresholds(2, 4);
    RequestHealth h;
    EXPECT_EQ(h.on_result({Outcome::Ok}, d), Quality::good());
    EXPECT_EQ(h.on_result({Outcome::Timeout}, d), std::nullopt);  // one miss: nothing to say yet
    EXPECT_EQ(h.on_result({Outcome::Timeout}, d), Quality::uncertain(QualityReason::LastUsable));
    EXPECT_EQ(h.on_result({Outcome::Timeout}, d), std::nullopt);  // unchanged: not published again
    EXPECT_EQ(h.on_result({Outcome::Timeout}, d), Quality::bad(QualityReason::NoCommunication));
    EXPECT_EQ(h.on_result({Outcome::Timeout}, d), std::nullopt);
    EXPECT_EQ(h.missed(), 5);
    EXPECT_EQ(h.on_result({Outcome::Ok}, d), Quality::good());
    EXPECT_EQ(h.missed(), 0);
}

TEST(ModbusHealth, ExceptionCodesMapToQualityReasons) {
    EXPECT_EQ(quality_for_exception(2),
              Quality::bad(QualityReason::ConfigurationError));  // illegal address
    EXPECT_EQ(quality_for_exception(1), Quality::bad(QualityReason::ConfigurationError));
    EXPECT_EQ(quality_for_exception(6), Quality::uncertain(QualityReason::Transient));  // busy
    EXPECT_EQ(quality_for_exception(5), Quality::uncertain(QualityReason::Transient));
    EXPECT_EQ(quality_for_exception(0x0A),
              Quality::bad(QualityReason::NoCommunication));  // gateway
    EXPECT_EQ(quality_for_exception(0x0B), Quality::bad(QualityReason::NoCommunication));
    EXPECT_EQ(quality_for_exception(4), Quality::bad(QualityReason::DeviceFailure));
    EXPECT_EQ(quality_for_exception(0x42), Quality::bad(QualityReason::DeviceFailure));
}

TEST(ModbusHealth, AnAnswerResetsTheMissedCountAndLiesAreBad) {
    const DeviceConfig d = thresholds(2, 3);
    RequestHealth h;
    h.on_result({Outcome::Timeout}, d);
    EXPECT_EQ(h.on_result({Outcome::Exception, 6}, d),
              Quality::uncertain(QualityReason::Transient));
    EXPECT_EQ(h.missed(), 0);
    EXPECT_EQ(h.on_result({Outcome::Timeout}, d),
              std::nullopt);  // 1 < uncertain_after: keep transient
    EXPECT_EQ(h.on_result({Outcome::Malformed}, d), Quality::bad(QualityReason::DeviceFailure));
    EXPECT_EQ(h.on_result({Outcome::LinkLost}, d), Quality::bad(QualityReason::NoCommunication));
    EXPECT_EQ(h.on_result({Outcome::LinkLost}, d), std::nullopt);
}

TEST(ModbusHealth, BackoffDoublesUpToItsCapAndResets) {
    Backoff b(100, 1000);
    EXPECT_EQ(b.next(), 100);
    EXPECT_EQ(b.next(), 200);
    EXPECT_EQ(b.next(), 400);
    EXPECT_EQ(b.next(), 800);
    EXPECT_EQ(b.next(), 1000);
    EXPECT_EQ(b.next(), 1000);
    b.reset();
    EXPECT_EQ(b.next(), 100);
    Backoff huge(1, std::numeric_limits<std::int64_t>::max());
    for (int i = 0; i < 100; ++i) EXPECT_GT(huge.next(), 0);  // no overflow
}

TEST(ModbusHealth, ScheduleRunsTheEarliestGroupAndKeepsItsPhase) {
    PollSchedule s;
    const int fast = s.add(100, 0);
    const int slow = s.add(1000, 0);
    EXPECT_EQ(s.next(), fast);  // tie: the first added
    EXPECT_EQ(s.completed(fast, 7), 0);
    EXPECT_EQ(s.due(fast), 100);  // phase kept: not 107
    EXPECT_EQ(s.next(), slow);
    s.completed(slow, 12);
    EXPECT_EQ(s.due(slow), 1000);
    EXPECT_EQ(s.next(), fast);
}

TEST(ModbusHealth, ASlowLineSkipsMissedCyclesAndCountsThem) {
    PollSchedule s;
    const int g = s.add(100, 0);
    EXPECT_EQ(s.completed(g, 350), 3);  // cycles at 100, 200, 300 were missed
    EXPECT_EQ(s.due(g), 400);
    EXPECT_EQ(s.skipped(), 3);
    s.defer(g, 5000);
    EXPECT_EQ(s.due(g), 5000);
    s.defer(g, 10);  // never earlier
    EXPECT_EQ(s.due(g), 5000);
}

}  // namespace
}  // namespace fovea::adapters::modbus
