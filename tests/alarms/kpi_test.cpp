// EEMUA 191 KPIs: alarm rate per window, flood start and end with first-out, chattering.

#include "runtime/alarms/kpi.h"

#include <gtest/gtest.h>

#include "tests/alarms/harness.h"

namespace fovea::runtime::alarms {
namespace {

using namespace fovea::runtime::alarms::testing;

TEST(Kpi, AFloodBeginsAboveTenInTenMinutesEndsBelowFiveAndMarksTheFirstOut) {
    Harness h;
    for (int i = 0; i < 12; ++i) {
        h.signal(fmt::format("s{}", i));
        h.rule(fmt::format("A{}", i), alarms::AlarmKind::Hi, {fmt::format("s{}", i)}, 1.0);
    }
    h.build();
    for (int i = 0; i < 12; ++i)
        h.feed(static_cast<models::SignalId>(i), i * kS, 2.0);  // A0 .. A11, 1 s apart
    // The 11th alarm (A10 at 10 s) makes more than 10 in the window.
    const auto& rows = h.journal.rows;
    auto flood_start = std::find_if(rows.begin(), rows.end(),
                                    [](auto& e) { return e.event == JournalEvent::FloodStart; });
    ASSERT_NE(flood_start, rows.end());
    EXPECT_EQ(flood_start->t_ns, 10 * kS);
    EXPECT_EQ(flood_start->value, 11);
    const auto first_out = std::next(flood_start);
    ASSERT_NE(first_out, rows.end());
    EXPECT_EQ(first_out->event, JournalEvent::FirstOut);
    EXPECT_EQ(h.engine->rules()[first_out->rule].name, "A0");
    EXPECT_TRUE(h.view("A0").first_out);
    EXPECT_FALSE(h.view("A1").first_out);
    EXPECT_TRUE(h.engine->kpis().flood());
    // Twelve in the window; they leave at 600 + i s. Fewer than five remain once A0..A7
    // have left: at 607 s exactly, however coarse the ticks.
    h.tick(606 * kS + 500 * kMs);
    EXPECT_TRUE(h.engine->kpis().flood());
    h.tick(700 * kS);
    EXPECT_FALSE(h.engine->kpis().flood());
    EXPECT_EQ(rows.back().event, JournalEvent::FloodEnd);
    EXPECT_EQ(rows.back().t_ns, 607 * kS);
    EXPECT_EQ(rows.back().value, 4);
    EXPECT_FALSE(h.view("A0").first_out);
    const KpiView v = h.engine->kpis().view(700 * kS);
    EXPECT_EQ(v.floods, 1u);
    EXPECT_EQ(v.time_in_flood_ns, 597 * kS);
    EXPECT_EQ(v.peak_in_window, 12u);
    EXPECT_EQ(v.annunciated, 12u);
    EXPECT_EQ(v.in_window, 0u);  // the last one (A11) left at 611 s
}

TEST(Kpi, ChatteringIsThreeAnnunciationsWithinAMinuteAndEndsExactly) {
    Harness h;
    const auto id = h.signal("level");
    h.rule("Chatty", alarms::AlarmKind::Hi, {"level"}, 1.0);
    h.build();
    for (int k = 0; k < 3; ++k) {
        h.feed(id, k * 10 * kS, 2.0);
        h.feed(id, k * 10 * kS + 1 * kS, 0.0);
        EXPECT_EQ(h.view("Chatty").chattering, k == 2) << k;
    }
    h.tick(60 * kS - 1);
    EXPECT_TRUE(h.view("Chatty").chattering);
    h.tick(60 * kS);  // the first of the three leaves the minute
    EXPECT_FALSE(h.view("Chatty").chattering);
    EXPECT_EQ(h.engine->kpis().view(60 * kS).chattered, 1u);
}

TEST(Kpi, StandingAlarmsAndTheirAgeInTheSnapshot) {
    Harness h;
    const auto id = h.signal("level");
    h.rule("Stuck", alarms::AlarmKind::Hi, {"level"}, 1.0);
    h.build(alarms::AlarmSettings{.standing_after_ns = 30 * kS});
    h.feed(id, 5 * kS, 2.0);
    h.tick(20 * kS);
    h.engine->publish();
    EXPECT_EQ(h.engine->snapshot()->standing, 1u);
    EXPECT_EQ(h.engine->snapshot()->long_standing, 0u);
    h.tick(35 * kS);
    h.engine->publish();
    const auto s = h.engine->snapshot();
    EXPECT_EQ(s->long_standing, 1u);
    EXPECT_EQ(s->t_ns - s->alarms[0].activated_ns, 30 * kS) << "the age of the standing alarm";
}

TEST(Kpi, TheAverageRateIsPerWindowOfObservedTime) {
    alarms::AlarmSettings settings;
    KpiTracker k(settings, 1);
    std::vector<KpiEvent> events;
    k.observe(0);
    for (int i = 0; i < 6; ++i) {
        k.advance(i * 300 * kS, events);
        k.annunciated(0, i * 300 * kS, events);
    }
    k.advance(1800 * kS, events);
    const KpiView v = k.view(1800 * kS);
    EXPECT_EQ(v.annunciated, 6u);
    EXPECT_DOUBLE_EQ(v.average_per_window, 2.0);  // 6 in 30 minutes: 2 per 10 minutes
    EXPECT_EQ(v.in_window, 1u);                   // (1200 s, 1800 s]: only the one at 1500 s
    EXPECT_TRUE(events.empty());
}

}  // namespace
}  // namespace fovea::runtime::alarms
