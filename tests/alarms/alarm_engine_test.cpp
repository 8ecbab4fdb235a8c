// The alarm engine against a fake clock: every rule kind, the delay edges, deadband,
// quality propagation, re-alarm, and the operator commands with their rejections.

#include "runtime/alarms/alarm_engine.h"

#include <gtest/gtest.h>

#include <thread>

#include "runtime/project.h"
#include "tests/alarms/harness.h"

namespace fovea::runtime::alarms {
namespace {

using namespace fovea::runtime::alarms::testing;
using alarms::AlarmKind;
using models::Quality;
using models::QualityReason;
using Action = OperatorCommand::Action;

// ---- delays ---------------------------------------------------------------------

class Delays : public ::testing::Test {
  protected:
    void SetUp() override {
        temp = h.signal("temp");
        auto& a = h.rule("High", AlarmKind::Hi, {"temp"}, 100.0);
        a.on_delay_ns = 2 * kS;
        a.off_delay_ns = 1 * kS;
        h.build();
    }
    // Samples every 100 ms from `from` (inclusive) to `to` (exclusive).
    void hold(std::int64_t from, std::int64_t to, double value) {
        for (std::int64_t t = from; t < to; t += 100 * kMs) h.feed(temp, t, value);
    }
    Harness h;
    models::SignalId temp{};
};

TEST_F(Delays, RaisesExactlyWhenTheOnDelayHasElapsed) {
    hold(0, 1 * kS, 50);
    hold(1 * kS, 3 * kS, 120);  // above from 1.000 s; the last sample is at 2.900 s
    h.tick(3 * kS - 1);
    EXPECT_EQ(h.state("High"), AlarmState::Normal) << "one nanosecond before the delay is over";
    h.tick(3 * kS);
    EXPECT_EQ(h.state("High"), AlarmState::Unacknowledged);
    ASSERT_EQ(h.events(), std::vector<std::string>{"3.000 High normal->unack activate"});
}

TEST_F(Delays, ARaiseIsStampedAtItsDueTimeEvenWhenNoTickCameThen) {
    hold(0, 1 * kS, 50);
    h.feed(temp, 1 * kS, 120);
    h.feed(temp, 7 * kS, 120);  // a slow signal: the next sample comes 6 s later
    ASSERT_EQ(h.journal.rows.size(), 1u);
    EXPECT_EQ(h.journal.rows[0].t_ns, 3 * kS);
}

TEST_F(Delays, AConditionThatEndsOneSampleEarlyNeverRaises) {
    hold(0, 1 * kS, 50);
    hold(1 * kS, 2'900 * kMs, 120);
    h.feed(temp, 2'999 * kMs, 99);  // back below before 3.000 s
    hold(3 * kS, 10 * kS, 99);
    h.tick(10 * kS);
    EXPECT_TRUE(h.journal.rows.empty()) << h.events().front();
}

TEST_F(Delays, ASampleAtTheDueTimeComesAfterTheRaise) {
    hold(1 * kS, 3 * kS, 120);
    h.feed(temp, 3 * kS, 50);  // exactly at the due time: the condition held for the whole delay
    EXPECT_EQ(h.count(JournalEvent::Activate), 1u);
    EXPECT_TRUE(h.view("High").active);
}

TEST_F(Delays, ClearsExactlyWhenTheOffDelayHasElapsed) {
    hold(0, 4 * kS, 120);  // raised at 2.000 s
    hold(4 * kS, 5 * kS, 50);
    h.tick(5 * kS - 1);
    EXPECT_TRUE(h.view("High").active);
    h.tick(5 * kS);
    EXPECT_FALSE(h.view("High").active);
    EXPECT_EQ(h.events().back(), "5.000 High unack->rtn_unack clear");
}

TEST_F(Delays, ABriefReturnInsideTheOffDelayDoesNotClear) {
    hold(0, 4 * kS, 120);
    hold(4 * kS, 4'900 * kMs, 50);
    hold(4'900 * kMs, 8 * kS, 120);
    h.tick(8 * kS);
    EXPECT_EQ(h.count(JournalEvent::Clear), 0u);
    EXPECT_EQ(h.count(JournalEvent::Activate), 1u);
}

// ---- deadband and limits --------------------------------------------------------

// A value hovering around the limit with noise of +-1: without a deadband it chatters,
// with a deadband wider than the noise it raises once and stays.
std::size_t activations_with_deadband(double deadband) {
    Harness h;
    const auto id = h.signal("level");
    h.rule("LevelHigh", AlarmKind::Hi, {"level"}, 80.0).deadband = deadband;
    h.build();
    std::uint64_t x = 12345;
    for (int i = 0; i < 2000; ++i) {
        x = x * 6364136223846793005ull +
            1442695040888963407ull;  // a fixed LCG: the same noise every run
        const double noise = static_cast<double>(x >> 11) * 0x1.0p-53 * 2.0 - 1.0;
        h.feed(id, i * 50 * kMs, 80.2 + noise);
    }
    return h.count(JournalEvent::Activate);
}

TEST(Deadband, PreventsChatterOfANoisySignalAroundTheLimit) {
    EXPECT_GT(activations_with_deadband(0.0), 100u);
    EXPECT_EQ(activations_with_deadband(1.5), 1u);
}

TEST(Limits, LowAlarmsClearOnlyAboveLimitPlusDeadband) {
    Harness h;
    const auto p = h.signal("pressure");
    h.rule("PressureLow", AlarmKind::Lo, {"pressure"}, 200.0).deadband = 3.0;
    h.rule("PressureLowLow", AlarmKind::LoLo, {"pressure"}, 150.0).deadband = 3.0;
    h.build();
    h.feed(p, 0, 210);
    h.feed(p, 1 * kS, 199.9);
    h.feed(p, 2 * kS, 202.9);  // inside the deadband: still low
    h.feed(p, 3 * kS, 149);
    h.feed(p, 4 * kS, 203.1);
    EXPECT_EQ(h.events(),
              (std::vector<std::string>{"1.000 PressureLow normal->unack activate",
                                        "3.000 PressureLowLow normal->unack activate",
                                        "4.000 PressureLow unack->rtn_unack clear",
                                        "4.000 PressureLowLow unack->rtn_unack clear"}));
}

// ---- other kinds ----------------------------------------------------------------

TEST(RateOfChange, RaisesOnAFastRiseOverTheWindowAndIgnoresTheOtherDirection) {
    Harness h;
    const auto t = h.signal("temp");
    auto& up = h.rule("RisingFast", AlarmKind::RateOfChange, {"temp"}, 1.0);
    up.direction = alarms::AlarmConfig::Direction::Rising;
    up.rate_window_ns = 1 * kS;
    up.deadband = 0.3;
    auto& down = h.rule("FallingFast", AlarmKind::RateOfChange, {"temp"}, 1.0);
    down.direction = alarms::AlarmConfig::Direction::Falling;
    h.build();
    // Flat 0-5 s, rising 2/s 5-10 s, flat after.
    for (std::int64_t ms = 0; ms <= 15'000; ms += 100) {
        const double s = static_cast<double>(ms) / 1000.0;
        h.feed(t, ms * kMs, s < 5 ? 20.0 : s < 10 ? 20.0 + 2.0 * (s - 5) : 30.0);
    }
    // The rate over the last second first exceeds 1/s at 5.6 s (1.2 per 1 s) and falls
    // below 0.7/s at 10.7 s (0.6 over the window).
    EXPECT_EQ(h.events(), (std::vector<std::string>{"5.600 RisingFast normal->unack activate",
                                                    "10.700 RisingFast unack->rtn_unack clear"}));
    EXPECT_EQ(h.view("FallingFast").activations, 0u);
}

TEST(Deviation, NamesTheSensorThatDriftsFromTheMedian) {
    Harness h;
    for (const char* w : {"fl", "fr", "rl", "rr"}) h.signal(w);
    auto& d = h.rule("WheelsDisagree", AlarmKind::Deviation, {"fl", "fr", "rl", "rr"}, 5.0);
    d.deadband = 1.0;
    h.build();
    auto all = [&](std::int64_t t, double rr) {
        for (models::SignalId id = 0; id < 3; ++id) h.feed(id, t, 100.0 + 0.1 * id);
        h.feed(3, t, rr);
    };
    all(0, 100);
    all(1 * kS, 106);    // 5.85 from the median 100.15
    all(2 * kS, 104.5);  // 4.35: inside the deadband, still active
    all(3 * kS, 103);
    ASSERT_EQ(h.journal.rows.size(), 2u);
    EXPECT_EQ(h.journal.rows[0].event, JournalEvent::Activate);
    EXPECT_EQ(h.registry.info(h.journal.rows[0].signal).name, "rr");
    EXPECT_NEAR(h.journal.rows[0].value, 5.85, 1e-9);
    EXPECT_EQ(h.journal.rows[1].t_ns, 3 * kS);
}

TEST(State, EqualsAValueOrTestsABit) {
    Harness h;
    const auto mode = h.signal("mode");
    const auto flags = h.signal("flags");
    h.rule("LimpHome", AlarmKind::State, {"mode"}, 3.0);
    h.rule("OverTemperatureFlag", AlarmKind::State, {"flags"}).bit = 2;
    h.build();
    h.feed(mode, 0, 1);
    h.feed(flags, 0, 0b0011);
    h.feed(mode, 1 * kS, 3);
    h.feed(flags, 1 * kS, 0b0111);
    h.feed(flags, 2 * kS, 0b1011);
    h.feed(mode, 3 * kS, 2);
    EXPECT_EQ(h.events(),
              (std::vector<std::string>{"1.000 LimpHome normal->unack activate",
                                        "1.000 OverTemperatureFlag normal->unack activate",
                                        "2.000 OverTemperatureFlag unack->rtn_unack clear",
                                        "3.000 LimpHome unack->rtn_unack clear"}));
}

TEST(Stale, RaisesOnStalenessAndOnLostCommunicationAndClearsOnFreshData) {
    Harness h;
    const auto oil = h.signal("oil", 50 * kMs);
    h.rule("OilStale", AlarmKind::Stale, {"oil"});
    h.rule("OilBad", AlarmKind::BadQuality, {"oil"});
    h.build();
    h.feed(oil, 0, 300);
    h.engine->on_staleness(oil, 150 * kMs, true);
    h.engine->on_staleness(oil, 2 * kS, false);
    h.feed(oil, 2 * kS, 300);
    h.feed(oil, 3 * kS, 0, Quality::bad(QualityReason::NoCommunication));
    h.feed(oil, 4 * kS, 0, Quality::bad(QualityReason::SensorFailure));
    h.feed(oil, 5 * kS, 300);
    EXPECT_EQ(h.events(),
              (std::vector<std::string>{
                  "0.150 OilStale normal->unack activate", "2.000 OilStale unack->rtn_unack clear",
                  "3.000 OilStale rtn_unack->unack activate", "3.000 OilBad normal->unack activate",
                  "4.000 OilStale unack->rtn_unack clear", "5.000 OilBad unack->rtn_unack clear"}));
}

TEST(Stale, ASignalThatNeverArrivesIsLostCommunicationAfterTheStaleTime) {
    models::SignalRegistry registry;
    (void)registry.add({.name = "clock", .expected_period_ns = 10 * kMs});
    (void)registry.add({.name = "oil", .expected_period_ns = 50 * kMs});
    runtime::Project project;  // stale_factor 3
    alarms::AlarmConfig a;
    a.name = "OilSilent";
    a.kind = AlarmKind::Stale;
    a.signals = {"oil"};
    project.alarms.push_back(a);
    auto created =
        AlarmEngine::create(project.alarms, project.alarm_settings, project.stale_factor, registry);
    ASSERT_TRUE(created);
    AlarmEngine& engine = **created;
    Rows rows;
    engine.add_listener(rows);
    auto feed = [&](models::SignalId id, std::int64_t t) {
        const models::Sample s{t, 1.0, id, {}};
        engine.on_samples(std::span(&s, 1));
    };
    for (std::int64_t t = 0; t < 1000 * kMs; t += 10 * kMs)
        feed(0, t);  // only the other signal talks
    ASSERT_EQ(rows.rows.size(), 1u);
    EXPECT_EQ(rows.rows[0].t_ns, 150 * kMs) << "3 x 50 ms after the first data";
    EXPECT_EQ(rows.rows[0].event, JournalEvent::Activate);
    EXPECT_EQ(rows.rows[0].quality, Quality::bad(QualityReason::NoCommunication));
    feed(1, 1000 * kMs);  // the sender wakes up
    ASSERT_EQ(rows.rows.size(), 2u);
    EXPECT_EQ(rows.rows[1].event, JournalEvent::Clear);
}

// ---- quality propagation --------------------------------------------------------

TEST(Quality, ABadInputNeverClearsAnAlarmItMarksItQuestionable) {
    Harness h;
    const auto t = h.signal("temp");
    h.rule("High", AlarmKind::Hi, {"temp"}, 100.0);
    h.build();
    h.feed(t, 0, 120);
    h.feed(t, 1 * kS, 20, Quality::bad(QualityReason::SensorFailure));  // a failed sensor reads 20
    h.feed(t, 2 * kS, std::nan(""), Quality::good());
    EXPECT_TRUE(h.view("High").active);
    EXPECT_TRUE(h.view("High").questionable);
    h.feed(t, 3 * kS, 20);  // a good reading: now it may clear
    EXPECT_FALSE(h.view("High").active);
    EXPECT_FALSE(h.view("High").questionable);
    EXPECT_EQ(h.events(),
              (std::vector<std::string>{
                  "0.000 High normal->unack activate", "1.000 High unack->unack questionable",
                  "3.000 High unack->unack quality_good", "3.000 High unack->rtn_unack clear"}));
    EXPECT_EQ(h.journal.rows[1].quality, Quality::bad(QualityReason::SensorFailure));
}

TEST(Quality, ABadInputDoesNotRaiseEither) {
    Harness h;
    const auto t = h.signal("temp");
    h.rule("High", AlarmKind::Hi, {"temp"}, 100.0).on_delay_ns = 1 * kS;
    h.build();
    h.feed(t, 0, 120);                                                      // on-delay starts
    h.feed(t, 500 * kMs, 120, Quality::bad(QualityReason::DeviceFailure));  // the delay is void
    h.feed(t, 1'200 * kMs, 120);                                            // starts again
    h.tick(2 * kS);
    EXPECT_FALSE(h.view("High").active);
    h.tick(2'200 * kMs);
    EXPECT_EQ(h.journal.rows.back().t_ns, 2'200 * kMs);
    EXPECT_EQ(h.journal.rows.back().event, JournalEvent::Activate);
}

TEST(Quality, StaleInputsMakeAnActiveAlarmQuestionable) {
    Harness h;
    const auto t = h.signal("temp", 100 * kMs);
    h.rule("High", AlarmKind::Hi, {"temp"}, 100.0);
    h.build();
    h.feed(t, 0, 120);
    h.engine->on_staleness(t, 300 * kMs, true);
    EXPECT_TRUE(h.view("High").questionable);
    EXPECT_TRUE(h.view("High").active);
    EXPECT_EQ(h.view("High").quality, Quality::uncertain(QualityReason::Stale));
}

// ---- acknowledgement, re-alarm and commands -------------------------------------

TEST(Commands, AcknowledgeThenRealarmAfterTheRealarmTime) {
    Harness h;
    const auto t = h.signal("temp");
    h.rule("High", AlarmKind::Hi, {"temp"}, 100.0).realarm_ns = 60 * kS;
    h.build();
    h.feed(t, 0, 120);
    EXPECT_TRUE(h.command(Action::Acknowledge, "High", 10 * kS).accepted);
    h.tick(70 * kS - 1);
    EXPECT_EQ(h.state("High"), AlarmState::Acknowledged);
    h.tick(70 * kS);
    EXPECT_EQ(h.state("High"), AlarmState::Unacknowledged);
    EXPECT_EQ(h.events().back(), "70.000 High ack->unack realarm");
    EXPECT_EQ(h.view("High").annunciations, 2u);
}

TEST(Commands, RejectionsSayWhyAndChangeNothing) {
    Harness h;
    h.signal("temp");
    h.rule("High", AlarmKind::Hi, {"temp"}, 100.0);
    h.build();
    auto r = h.command(Action::Acknowledge, "High", 0);
    EXPECT_FALSE(r.accepted);
    EXPECT_EQ(r.message, "High: cannot acknowledge: there is nothing to acknowledge");
    r = h.command(Action::Acknowledge, "Nope", 0);
    EXPECT_EQ(r.message, "Nope: cannot acknowledge: no alarm has this name");
    r = h.command(Action::ShelveTimed, "High", 0, 10 * kS, "");
    EXPECT_EQ(r.message, "High: cannot shelve: give a reason");
    r = h.command(Action::ShelveTimed, "High", 0, 9 * 3600 * kS);
    EXPECT_FALSE(r.accepted);
    EXPECT_NE(r.message.find("at most 8h"), std::string::npos) << r.message;
    r = h.command(Action::Unshelve, "High", 0);
    EXPECT_EQ(r.message, "High: cannot unshelve: the alarm is not shelved");
    EXPECT_TRUE(h.journal.rows.empty());
    h.engine->publish();
    EXPECT_EQ(h.engine->snapshot()->commands_rejected, 5u);
}

TEST(Shelving, TimedShelvingExpiresExactlyAndAnActiveAlarmComesBackUnacknowledged) {
    Harness h;
    const auto t = h.signal("temp");
    h.rule("High", AlarmKind::Hi, {"temp"}, 100.0).message = "Too hot";
    h.build();
    h.feed(t, 0, 50);
    ASSERT_TRUE(
        h.command(Action::ShelveTimed, "High", 10 * kS, 5 * kS, "sensor being replaced").accepted);
    h.feed(t, 12 * kS, 120);  // activates while shelved: recorded, not annunciated
    EXPECT_EQ(h.state("High"), AlarmState::Shelved);
    h.tick(15 * kS - 1);
    EXPECT_EQ(h.state("High"), AlarmState::Shelved);
    h.tick(15 * kS);
    EXPECT_EQ(h.state("High"), AlarmState::Unacknowledged);
    EXPECT_EQ(h.events(), (std::vector<std::string>{"10.000 High normal->shelved shelve_timed",
                                                    "12.000 High shelved->shelved activate",
                                                    "15.000 High shelved->unack shelve_expired"}));
    EXPECT_EQ(h.journal.rows[0].note, "tester for 5s: sensor being replaced");
    EXPECT_EQ(h.journal.rows[1].note, "not annunciated: shelved: Too hot");
}

TEST(Shelving, OneShotShelvingEndsWhenTheAlarmReturnsToNormal) {
    Harness h;
    const auto t = h.signal("temp");
    h.rule("High", AlarmKind::Hi, {"temp"}, 100.0).message = "Too hot";
    h.build();
    h.feed(t, 0, 120);
    ASSERT_TRUE(h.command(Action::ShelveOneShot, "High", 1 * kS, 0, "known, fixing").accepted);
    h.feed(t, 2 * kS, 50);
    h.feed(t, 3 * kS, 120);  // a new activation is annunciated again
    EXPECT_EQ(h.events(),
              (std::vector<std::string>{
                  "0.000 High normal->unack activate", "1.000 High unack->shelved shelve_one_shot",
                  "2.000 High shelved->normal clear", "3.000 High normal->unack activate"}));
    EXPECT_EQ(h.journal.rows[0].note, "Too hot") << "an annunciated activation carries the message";
}

TEST(Suppression, ADesignConditionOnAnotherSignalHidesTheAlarmWithAHoldTime) {
    Harness h;
    const auto oil = h.signal("oil_pressure");
    const auto rpm = h.signal("engine_speed");
    auto& a = h.rule("OilLow", AlarmKind::Lo, {"oil_pressure"}, 100.0);
    a.suppress_when.push_back(when("engine_speed", alarms::SignalCondition::Op::Less, 400));
    a.suppress_hold_ns = 3 * kS;
    h.build();
    h.feed(rpm, 0, 0);         // engine off: suppressed
    h.feed(oil, 0, 0);         // no oil pressure, as expected with the engine off
    h.feed(rpm, 5 * kS, 800);  // started; pressure builds within the hold time
    h.feed(oil, 6 * kS, 250);
    h.tick(8 * kS);
    EXPECT_EQ(h.events(), (std::vector<std::string>{"0.000 OilLow normal->suppressed suppress",
                                                    "0.000 OilLow suppressed->suppressed activate",
                                                    "6.000 OilLow suppressed->suppressed clear",
                                                    "8.000 OilLow suppressed->normal unsuppress"}));
    h.feed(oil, 9 * kS, 50);  // a real low pressure with the engine running
    EXPECT_EQ(h.state("OilLow"), AlarmState::Unacknowledged);
}

TEST(OutOfService, FromTheProjectAndByCommand) {
    Harness h;
    const auto t = h.signal("temp");
    h.rule("High", AlarmKind::Hi, {"temp"}, 100.0).out_of_service = true;
    h.build();
    h.feed(t, 0, 120);
    EXPECT_EQ(h.state("High"), AlarmState::OutOfService);
    EXPECT_FALSE(h.command(Action::RemoveFromService, "High", 1 * kS).accepted);
    EXPECT_TRUE(h.command(Action::ReturnToService, "High", 2 * kS).accepted);
    EXPECT_EQ(h.state("High"), AlarmState::Unacknowledged);
    EXPECT_EQ(h.view("High").activations, 1u);
}

TEST(Requests, FromAnotherThreadAreAppliedAtTheNextTickAndPublished) {
    Harness h;
    const auto t = h.signal("temp");
    h.rule("High", AlarmKind::Hi, {"temp"}, 100.0);
    h.build();
    h.feed(t, 0, 120);
    std::thread gui([&] {
        OperatorCommand c;
        c.alarm = "High";
        h.engine->request(c);
    });
    gui.join();
    EXPECT_EQ(h.state("High"), AlarmState::Unacknowledged) << "not before the engine's next tick";
    h.tick(10 * kMs);
    EXPECT_EQ(h.state("High"), AlarmState::Acknowledged);
    const auto snapshot = h.engine->snapshot();
    ASSERT_EQ(snapshot->alarms.size(), 1u);
    EXPECT_EQ(snapshot->alarms[0].state, AlarmState::Acknowledged);
    EXPECT_EQ(snapshot->t_ns, 10 * kMs);
    EXPECT_EQ(snapshot->standing, 1u);
}

}  // namespace
}  // namespace fovea::runtime::alarms
