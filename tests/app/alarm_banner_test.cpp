// The alarm banner: which alarm it shows (priority, then active before returned, then
// oldest), its counts, the flashing cue that stops on acknowledgement, the Ack button
// through the engine's request queue, the flood indicator; on the demo scenario.

#include "runtime/app/gui/alarm_banner.h"

#include <gtest/gtest.h>

#include <QPushButton>
#include <QTest>

#include "runtime/app/gui/alarm_feed.h"
#include "runtime/app/gui/alarm_style.h"
#include "tests/app/alarm_ui_fixture.h"

namespace fovea::runtime::app::gui {
namespace {

using models::AlarmPriority;
using runtime::alarms::AlarmState;
using namespace testing;

runtime::alarms::Rule rule(std::string name, AlarmPriority p) {
    runtime::alarms::Rule r;
    r.name = std::move(name);
    r.priority = p;
    return r;
}

runtime::alarms::AlarmView view(AlarmState s, std::int64_t activated_s) {
    runtime::alarms::AlarmView v;
    v.state = s;
    v.active = s == AlarmState::Unacknowledged || s == AlarmState::Acknowledged;
    v.activated_ns = activated_s * kS;
    v.since_ns = activated_s * kS;
    return v;
}

TEST(BannerContent, PriorityFirstThenActiveBeforeReturnedThenOldest) {
    const std::vector<runtime::alarms::Rule> rules{rule("LowOld", AlarmPriority::Low),
                                                   rule("HighReturned", AlarmPriority::High),
                                                   rule("HighLate", AlarmPriority::High),
                                                   rule("HighEarly", AlarmPriority::High),
                                                   rule("CriticalAcked", AlarmPriority::Critical),
                                                   rule("CriticalShelved", AlarmPriority::Critical),
                                                   rule("MediumNormal", AlarmPriority::Medium)};
    runtime::alarms::AlarmSnapshot s;
    s.alarms = {view(AlarmState::Unacknowledged, 1), view(AlarmState::ReturnedUnacknowledged, 5),
                view(AlarmState::Unacknowledged, 9), view(AlarmState::Unacknowledged, 7),
                view(AlarmState::Acknowledged, 0),   view(AlarmState::Shelved, 0),
                view(AlarmState::Normal, -1)};
    BannerContent c = banner_content(s, rules);
    ASSERT_TRUE(c.alarm);
    EXPECT_EQ(rules[*c.alarm].name,
              "HighEarly");  // not the older returned one, not the acked critical
    EXPECT_TRUE(c.unacknowledged);
    EXPECT_EQ(c.counts[0].unacknowledged, 0u);
    EXPECT_EQ(c.counts[0].shown, 1u);  // the shelved critical is hidden, not shown
    EXPECT_EQ(c.counts[1].unacknowledged, 3u);
    EXPECT_EQ(c.counts[1].shown, 3u);
    EXPECT_EQ(c.counts[2].shown, 0u);
    EXPECT_EQ(c.counts[3].unacknowledged, 1u);
    EXPECT_EQ(c.hidden, 1u);

    // Only returned-unack highs left besides the acked critical: the returned one.
    s.alarms[2].state = s.alarms[3].state = AlarmState::Acknowledged;
    c = banner_content(s, rules);
    ASSERT_TRUE(c.alarm);
    EXPECT_EQ(rules[*c.alarm].name, "HighReturned");

    // Nothing unacknowledged: the most important standing alarm, not flashing.
    s.alarms[0].state = s.alarms[1].state = AlarmState::Acknowledged;
    c = banner_content(s, rules);
    ASSERT_TRUE(c.alarm);
    EXPECT_EQ(rules[*c.alarm].name, "CriticalAcked");
    EXPECT_FALSE(c.unacknowledged);

    for (auto& v : s.alarms) v.state = AlarmState::Normal;
    c = banner_content(s, rules);
    EXPECT_FALSE(c.alarm);
    EXPECT_EQ(c.hidden, 0u);
}

// The demo at 100 s: the banner's alarm and counts against the golden journal.
TEST(AlarmBanner, ShowsTheMostImportantUnacknowledgedDemoAlarmAndCounts) {
    DemoAlarms demo(100 * kS);
    AlarmBanner banner(demo.feed());
    banner.resize(1280, 40);
    banner.show();
    banner.refresh_at(0);

    const auto expected = journal_states_at(demo.data_time());
    std::array<PriorityCount, 4> counts{};
    int best_rank = 4;
    std::string best;
    for (const auto& [name, state] : expected) {
        const auto& r = demo.session().alarms().rules()[demo.rule(name)];
        const int rank = priority_rank(r.priority);
        if (state == AlarmState::Normal || hidden_state(state)) continue;
        ++counts[rank].shown;
        if (!needs_acknowledgement(state)) continue;
        ++counts[rank].unacknowledged;
        if (rank < best_rank) best_rank = rank, best = name;
    }
    ASSERT_EQ(best, "CoolantOverheat")
        << "the scenario changed: read tests/alarms/golden/demo_journal.csv";
    ASSERT_TRUE(banner.content().alarm);
    EXPECT_EQ(demo.session().alarms().rules()[*banner.content().alarm].name, best);
    for (int p = 0; p < 4; ++p) {
        EXPECT_EQ(banner.content().counts[p].shown, counts[p].shown) << "priority " << p;
        EXPECT_EQ(banner.content().counts[p].unacknowledged, counts[p].unacknowledged)
            << "priority " << p;
    }
    // Message, value with its unit, and the words for priority and state are all there.
    const QString text = banner.summary();
    EXPECT_TRUE(text.contains("Engine overheating: reduce load")) << text.toStdString();
    EXPECT_TRUE(text.contains("1 Critical | UNACK | CoolantOverheat")) << text.toStdString();
    EXPECT_TRUE(
        text.contains(QString::number(demo.view("CoolantOverheat").value, 'g', 5) + " degC"))
        << text.toStdString();
    EXPECT_TRUE(text.contains("critical 1/1")) << text.toStdString();
    EXPECT_FALSE(text.contains("FLOOD"));

    // Flashing: the two phases paint differently.
    EXPECT_TRUE(banner.flashing());
    EXPECT_TRUE(banner.ack_button()->isEnabled());
    const QImage on = banner.grab().toImage();
    banner.refresh_at(AlarmBanner::kFlashPeriodMs / 2 + 10);
    EXPECT_FALSE(banner.flash_on());
    const QImage off = banner.grab().toImage();
    save_for_looking(off, "banner_100s_flash_off");
    EXPECT_GT(differing_fraction(on, off), 0.001);
    banner.refresh_at(0);
    expect_matches_golden(banner.grab().toImage(), "banner_100s");
}

TEST(AlarmBanner, AckClickAcknowledgesTheShownAlarmAndFlashingStopsOnceAllAreAcknowledged) {
    DemoAlarms demo(100 * kS);
    AlarmBanner banner(demo.feed());
    banner.resize(1280, 40);
    banner.show();
    banner.refresh_at(0);
    const auto& rules = demo.session().alarms().rules();
    ASSERT_TRUE(banner.content().alarm);
    const std::uint32_t first = *banner.content().alarm;

    QTest::mouseClick(banner.ack_button(), Qt::LeftButton);
    // Sent, not applied: the engine has not ticked yet, so the snapshot still says unack.
    EXPECT_EQ(demo.feed().commands_sent(), 1u);
    EXPECT_EQ(demo.feed().pending(first), "ack requested");
    banner.refresh_at(0);
    EXPECT_FALSE(banner.ack_button()->isEnabled());  // one click, one command
    EXPECT_EQ(demo.feed().snapshot().alarms[first].state, AlarmState::Unacknowledged);
    QTest::mouseClick(banner.ack_button(), Qt::LeftButton);
    EXPECT_EQ(demo.feed().commands_sent(), 1u);

    demo.advance();
    banner.refresh_at(0);
    EXPECT_EQ(demo.feed().snapshot().alarms[first].state, AlarmState::Acknowledged);
    EXPECT_TRUE(demo.feed().pending(first).isEmpty());
    ASSERT_TRUE(banner.content().alarm);
    EXPECT_NE(*banner.content().alarm, first);
    EXPECT_EQ(rules[*banner.content().alarm].name, "CoolantHigh");  // the next by priority
    EXPECT_TRUE(banner.flashing());

    // Acknowledge what the banner shows until nothing needs it.
    int clicks = 1;
    while (banner.flashing() && clicks < 20) {
        const auto shown = *banner.content().alarm;
        QTest::mouseClick(banner.ack_button(), Qt::LeftButton);
        demo.advance();
        banner.refresh_at(0);
        ++clicks;
        EXPECT_FALSE(needs_acknowledgement(demo.feed().snapshot().alarms[shown].state))
            << rules[shown].name;
    }
    const auto unack = journal_states_at(demo.data_time());
    EXPECT_EQ(clicks, std::count_if(unack.begin(), unack.end(),
                                    [](const auto& e) { return needs_acknowledgement(e.second); }));
    EXPECT_FALSE(banner.flashing());
    EXPECT_FALSE(banner.ack_button()->isEnabled());
    // Still standing: the acknowledged critical alarm, steady in both phases.
    ASSERT_TRUE(banner.content().alarm);
    EXPECT_EQ(*banner.content().alarm, first);
    EXPECT_FALSE(banner.content().unacknowledged);
    const QImage a = banner.grab().toImage();
    banner.refresh_at(AlarmBanner::kFlashPeriodMs / 2 + 10);
    EXPECT_TRUE(banner.flash_on());
    EXPECT_EQ(differing_fraction(a, banner.grab().toImage()), 0.0);
    expect_matches_golden(a, "banner_acknowledged");
}

// A narrow banner (a window with its docks open on a small screen) keeps the alarm's
// state and name; the counts give way, least important first.
TEST(AlarmBanner, NarrowKeepsTheAlarmAndDropsTheLeastImportantCounts) {
    DemoAlarms demo(100 * kS);
    AlarmBanner wide(demo.feed()), narrow(demo.feed());
    wide.resize(1280, 40);
    narrow.resize(460, 40);
    for (AlarmBanner* b : {&wide, &narrow}) {
        b->show();
        b->refresh_at(0);
    }
    const QImage w = wide.grab().toImage(), n = narrow.grab().toImage();
    save_for_looking(n, "banner_100s_narrow");
    // The left part (cue, state, name) is painted the same at both widths.
    const QRect left(0, 0, 260, 40);
    EXPECT_EQ(w.copy(left), n.copy(left)) << "the alarm's state and name lost their room";
}

TEST(AlarmBanner, ShowsAFloodWithItsFirstOutAlarm) {
    auto project = demo_project();
    project.alarm_settings.flood_start = 3;  // the demo's five annunciations by 100 s make a flood
    project.alarm_settings.flood_end = 1;
    DemoAlarms demo(100 * kS, project);
    AlarmBanner banner(demo.feed());
    banner.resize(1280, 40);
    banner.show();
    banner.refresh_at(0);
    const auto& k = demo.feed().snapshot().kpis;
    ASSERT_TRUE(k.flood);
    ASSERT_LT(k.first_out_rule, demo.session().alarms().rules().size());
    // The first-out is the oldest annunciation in the window: the slow puncture at 54 s.
    EXPECT_EQ(demo.session().alarms().rules()[k.first_out_rule].name, "TyrePressureLowRL");
    const QString text = banner.summary();
    EXPECT_TRUE(text.contains("FLOOD")) << text.toStdString();
    EXPECT_TRUE(text.contains("first out: TyrePressureLowRL")) << text.toStdString();
    EXPECT_TRUE(text.contains(QString("%1 alarms / 10min").arg(k.in_window))) << text.toStdString();
    expect_matches_golden(banner.grab().toImage(), "banner_flood");
}

}  // namespace
}  // namespace fovea::runtime::app::gui
