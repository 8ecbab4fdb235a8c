// The window's command path: the alarm widgets read a session only through its
// SessionView and send the operator's actions to it as commands, which reach the alarm
// engine; swapped to another session (a replay's seek back), they read that one.

#include "runtime/session_view.h"

#include <gtest/gtest.h>

#include "runtime/app/gui/alarm_feed.h"
#include "runtime/app/gui/alarm_list.h"
#include "tests/app/alarm_ui_fixture.h"
#include "tests/app/recording_view.h"

namespace fovea::runtime::app::gui {
namespace {

using runtime::alarms::AlarmState;
using runtime::alarms::OperatorCommand;
using namespace testing;

TEST(SessionView, AnAcknowledgeFromTheAlarmListReachesTheEngineAsACommand) {
    DemoAlarms demo(100 * kS);
    fovea::testing::RecordingView view(demo.session());
    AlarmFeed feed(view);
    feed.set_operator_name("tester");
    feed.update(demo.data_time());
    AlarmList list(feed);
    list.refresh();
    const std::uint32_t coolant = demo.rule("CoolantHigh");
    ASSERT_EQ(feed.snapshot().alarms[coolant].state, AlarmState::Unacknowledged);
    const std::uint64_t applied = feed.snapshot().commands_applied;

    list.select_rule(coolant);
    ASSERT_EQ(list.selected_rules(), std::vector<std::uint32_t>{coolant});
    list.acknowledge_selected();
    ASSERT_EQ(view.requests.size(), 1u) << "one command, through the view";
    EXPECT_EQ(view.requests[0].action, OperatorCommand::Action::Acknowledge);
    EXPECT_EQ(view.requests[0].alarm, "CoolantHigh");
    EXPECT_EQ(view.requests[0].user, "tester");
    EXPECT_EQ(feed.pending(coolant), "ack requested") << "not applied until the engine ticks";
    EXPECT_EQ(feed.snapshot().alarms[coolant].state, AlarmState::Unacknowledged);

    demo.advance();  // the engine's next tick takes the queued command
    feed.update(demo.data_time());
    EXPECT_EQ(feed.snapshot().alarms[coolant].state, AlarmState::Acknowledged);
    EXPECT_EQ(feed.snapshot().commands_applied, applied + 1);
    EXPECT_TRUE(feed.pending(coolant).isEmpty());
}

TEST(SessionView, AFeedSwappedToAnotherSessionReadsItAndForgetsWhatWasPending) {
    DemoAlarms later(100 * kS), earlier(60 * kS);
    AlarmFeed feed(later.session());
    feed.update(later.data_time());
    const std::uint32_t coolant = later.rule("CoolantHigh");
    const std::uint32_t tyre = later.rule("TyrePressureLowRL");
    ASSERT_TRUE(feed.acknowledge(coolant).isEmpty());
    ASSERT_FALSE(feed.pending(coolant).isEmpty());

    feed.set_session(earlier.session());
    feed.update(earlier.data_time());
    EXPECT_TRUE(feed.changed()) << "the widgets redraw for the new session";
    EXPECT_EQ(feed.snapshot().alarms[coolant].state, AlarmState::Normal) << "raised at 83.6 s";
    EXPECT_TRUE(feed.pending(coolant).isEmpty()) << "the earlier session never got it";
    // A command to the new session is pending until that session takes it.
    ASSERT_EQ(feed.snapshot().alarms[tyre].state, AlarmState::Unacknowledged);
    ASSERT_TRUE(feed.acknowledge(tyre).isEmpty());
    feed.update(earlier.data_time());
    EXPECT_EQ(feed.pending(tyre), "ack requested");
    earlier.advance();
    feed.update(earlier.data_time());
    EXPECT_TRUE(feed.pending(tyre).isEmpty());
    EXPECT_EQ(feed.snapshot().alarms[tyre].state, AlarmState::Acknowledged);
}

}  // namespace
}  // namespace fovea::runtime::app::gui
