// The alarm list dock on the demo scenario: the alarms of the golden journal listed
// with their states, acknowledging by click and by key, shelving with a reason and a
// duration in the inline form (and its refusals), removal from service, the engine's
// rejections, questionable values, first-out in a flood, filtering and sorting.

#include "runtime/app/gui/alarm_list.h"

#include <gtest/gtest.h>

#include <QComboBox>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTableView>
#include <QTest>
#include <QToolButton>
#include <set>

#include "runtime/app/gui/alarm_feed.h"
#include "runtime/app/gui/alarm_style.h"
#include "tests/app/alarm_ui_fixture.h"

namespace fovea::runtime::app::gui {
namespace {

using runtime::alarms::AlarmState;
using Group = AlarmFilter::StateGroup;
using namespace testing;

class AlarmListTest : public ::testing::Test {
  protected:
    explicit AlarmListTest(runtime::Project project = demo_project())
        : demo(100 * kS, std::move(project)) {
        list = std::make_unique<AlarmList>(demo.feed());
        list->resize(1280, 360);
        list->show();
        // Keys reach shortcuts only in the active window (as in the control room).
        list->activateWindow();
        EXPECT_TRUE(QTest::qWaitForWindowActive(list.get()));
        list->refresh();
    }
    // The engine takes the queued commands; the list shows the new snapshot.
    void apply() {
        demo.advance();
        list->refresh();
    }
    std::string name(std::uint32_t r) { return demo.session().alarms().rules()[r].name; }
    std::vector<std::string> listed() {
        std::vector<std::string> names;
        for (auto r : list->listed_rules()) names.push_back(name(r));
        return names;
    }
    std::set<std::string> listed_set() {
        const auto names = listed();
        return {names.begin(), names.end()};
    }
    QString cell(const std::string& alarm, int column) {
        const auto& f = list->filter();
        for (int row = 0; row < f.rowCount(); ++row)
            if (name(f.rule_at(row)) == alarm) return f.index(row, column).data().toString();
        ADD_FAILURE() << alarm << " is not listed";
        return {};
    }
    void select(const std::string& alarm) {
        list->select_rule(demo.rule(alarm));
        ASSERT_EQ(list->selected_rules(), std::vector<std::uint32_t>{demo.rule(alarm)}) << alarm;
    }
    void show_group(Group g) {
        list->state_box()->setCurrentIndex(static_cast<int>(g));
        ASSERT_EQ(list->filter().state_group(), g);
    }
    void click_header(int column) {
        QHeaderView* h = list->view()->horizontalHeader();
        QTest::mouseClick(h->viewport(), Qt::LeftButton, {},
                          QPoint(h->sectionViewportPosition(column) + h->sectionSize(column) / 2,
                                 h->height() / 2));
    }

    DemoAlarms demo;
    std::unique_ptr<AlarmList> list;
};

TEST_F(AlarmListTest, ListsTheAlarmsOfTheGoldenJournalWithTheirStates) {
    const auto expected = journal_states_at(demo.data_time());
    std::set<std::string> attention;
    for (const auto& [alarm, state] : expected)
        if (state != AlarmState::Normal && !hidden_state(state)) attention.insert(alarm);
    ASSERT_EQ(attention.size(), 5u)
        << "the scenario changed: read tests/alarms/golden/demo_journal.csv";
    EXPECT_EQ(listed_set(), attention);
    for (const auto& alarm : attention) {
        EXPECT_EQ(cell(alarm, AlarmTableModel::State), state_text(expected.at(alarm))) << alarm;
        const auto& rule = demo.session().alarms().rules()[demo.rule(alarm)];
        EXPECT_EQ(cell(alarm, AlarmTableModel::Message).toStdString(), rule.message);
        EXPECT_EQ(cell(alarm, AlarmTableModel::Priority), priority_text(rule.priority));
        EXPECT_TRUE(cell(alarm, AlarmTableModel::Value)
                        .startsWith(QString::number(demo.view(alarm).value, 'g', 5)))
            << alarm << ": " << cell(alarm, AlarmTableModel::Value).toStdString();
        EXPECT_EQ(cell(alarm, AlarmTableModel::Quality), "good");
    }
    EXPECT_TRUE(cell("CoolantRisingFast", AlarmTableModel::Value).endsWith("degC/s"));
    EXPECT_TRUE(cell("TyrePressureLowRL", AlarmTableModel::Value).endsWith("kPa"));
    EXPECT_TRUE(cell("TyrePressureLowRL", AlarmTableModel::Since).startsWith("54.0 s"))
        << cell("TyrePressureLowRL", AlarmTableModel::Since).toStdString();
    // Every rule, the normal ones too, in the "all" group.
    show_group(Group::All);
    EXPECT_EQ(list->filter().rowCount(), static_cast<int>(demo.session().alarms().rules().size()));
    EXPECT_EQ(cell("OilPressureLow", AlarmTableModel::State), "NORMAL");
    EXPECT_TRUE(list->status_label()->text().startsWith("9 of 9 alarms listed"))
        << list->status_label()->text().toStdString();
    expect_matches_golden(
        [&] {
            show_group(Group::NeedsAttention);
            return list->grab().toImage();
        }(),
        "alarm_list_100s");
}

TEST_F(AlarmListTest, KeyAAcknowledgesTheSelectedAlarm) {
    select("WheelSpeedDeviation");
    list->view()->setFocus();
    QTest::keyClick(list->view(), Qt::Key_A);
    EXPECT_EQ(demo.feed().commands_sent(), 1u);
    list->refresh();
    EXPECT_EQ(cell("WheelSpeedDeviation", AlarmTableModel::State), "UNACK (ack requested)");
    EXPECT_FALSE(list->ack_button()->isEnabled());
    apply();
    EXPECT_EQ(demo.view("WheelSpeedDeviation").state, AlarmState::Acknowledged);
    EXPECT_EQ(cell("WheelSpeedDeviation", AlarmTableModel::State), "ACK");
    EXPECT_EQ(demo.view("CoolantHigh").state, AlarmState::Unacknowledged);  // only the selected one

    // Nothing to acknowledge: refused here, never sent.
    QTest::keyClick(list->view(), Qt::Key_A);
    EXPECT_EQ(demo.feed().commands_sent(), 1u);
    EXPECT_TRUE(
        list->message_label()->text().contains("WheelSpeedDeviation: nothing to acknowledge"))
        << list->message_label()->text().toStdString();
}

TEST_F(AlarmListTest, AckButtonAndAckAllListed) {
    select("CoolantHigh");
    QTest::mouseClick(list->ack_button(), Qt::LeftButton);
    apply();
    EXPECT_EQ(demo.view("CoolantHigh").state, AlarmState::Acknowledged);

    // Ack all listed takes only what is listed: filter to the medium ones first.
    list->priority_button(0)->click();
    list->priority_button(1)->click();
    list->priority_button(3)->click();
    EXPECT_EQ(listed_set(), (std::set<std::string>{"TyrePressureLowRL", "WheelSpeedDeviation"}));
    QTest::mouseClick(list->ack_listed_button(), Qt::LeftButton);
    apply();
    EXPECT_EQ(demo.view("TyrePressureLowRL").state, AlarmState::Acknowledged);
    EXPECT_EQ(demo.view("WheelSpeedDeviation").state, AlarmState::Acknowledged);
    EXPECT_EQ(demo.view("CoolantOverheat").state, AlarmState::Unacknowledged);
    EXPECT_FALSE(list->ack_listed_button()->isEnabled());

    // All priorities again: the returned one becomes normal on acknowledgement and leaves.
    for (int p : {0, 1, 3}) list->priority_button(p)->click();
    QTest::mouseClick(list->ack_listed_button(), Qt::LeftButton);
    apply();
    EXPECT_EQ(demo.view("CoolantRisingFast").state, AlarmState::Normal);
    EXPECT_EQ(listed_set(), (std::set<std::string>{"CoolantHigh", "CoolantOverheat",
                                                   "TyrePressureLowRL", "WheelSpeedDeviation"}));
    for (auto r : list->listed_rules())
        EXPECT_EQ(demo.feed().snapshot().alarms[r].state, AlarmState::Acknowledged);
    EXPECT_EQ(demo.feed().snapshot().commands_rejected, 0u);
}

TEST_F(AlarmListTest, ShelvingNeedsAReasonThenHidesTheAlarmAndRecordsTheNote) {
    select("TyrePressureLowRL");
    QTest::mouseClick(list->shelve_button(), Qt::LeftButton);
    ASSERT_TRUE(list->form()->isVisible());  // inline, in the dock: no dialog
    QTest::mouseClick(list->confirm_button(), Qt::LeftButton);
    EXPECT_TRUE(list->form()->isVisible());
    EXPECT_TRUE(list->message_label()->text().contains("give a reason"))
        << list->message_label()->text().toStdString();
    EXPECT_EQ(demo.feed().commands_sent(), 0u);

    // A duration that is not one is refused too.
    QTest::keyClicks(list->reason_field(), "sensor replaced on Monday");
    list->duration_box()->setEditText("soon");
    QTest::mouseClick(list->confirm_button(), Qt::LeftButton);
    EXPECT_TRUE(list->message_label()->text().contains("'soon' is not a duration"));
    save_for_looking(list->grab().toImage(), "alarm_list_shelve_form");
    EXPECT_EQ(demo.feed().commands_sent(), 0u);

    list->duration_box()->setEditText("1h");
    const std::int64_t sent_at = demo.data_time();
    QTest::keyClick(list->reason_field(), Qt::Key_Return);  // Enter confirms
    EXPECT_FALSE(list->form()->isVisible());
    EXPECT_EQ(demo.feed().commands_sent(), 1u);
    apply();
    const auto& v = demo.view("TyrePressureLowRL");
    EXPECT_EQ(v.state, AlarmState::Shelved);
    EXPECT_EQ(v.shelve, runtime::alarms::ShelveKind::Timed);
    EXPECT_GE(v.shelved_until_ns, sent_at + 3600 * kS);
    EXPECT_LE(v.shelved_until_ns, demo.data_time() + 3600 * kS);
    EXPECT_EQ(v.operator_note, "tester for 1h: sensor replaced on Monday");
    EXPECT_EQ(listed_set().count("TyrePressureLowRL"), 0u);  // hidden from the attention list

    show_group(Group::Shelved);
    EXPECT_EQ(listed(), std::vector<std::string>{"TyrePressureLowRL"});
    EXPECT_EQ(cell("TyrePressureLowRL", AlarmTableModel::Note),
              "tester for 1h: sensor replaced on Monday");
    EXPECT_EQ(cell("TyrePressureLowRL", AlarmTableModel::State), "SHELVED, active");
    EXPECT_TRUE(
        cell("TyrePressureLowRL", AlarmTableModel::ShelvedUntil).contains("(in 59 min 59 s)") ||
        cell("TyrePressureLowRL", AlarmTableModel::ShelvedUntil).contains("(in 1 h 0 min)"))
        << cell("TyrePressureLowRL", AlarmTableModel::ShelvedUntil).toStdString();
    show_group(Group::Hidden);
    EXPECT_EQ(listed(), std::vector<std::string>{"TyrePressureLowRL"});
    EXPECT_TRUE(list->status_label()->text().contains("1 shelved, suppressed or out of service"));

    // Unshelved while its condition is active, it comes back unacknowledged.
    select("TyrePressureLowRL");
    QTest::mouseClick(list->unshelve_button(), Qt::LeftButton);
    apply();
    EXPECT_EQ(demo.view("TyrePressureLowRL").state, AlarmState::Unacknowledged);
    EXPECT_TRUE(listed().empty());
    show_group(Group::NeedsAttention);
    EXPECT_EQ(listed_set().count("TyrePressureLowRL"), 1u);
}

TEST_F(AlarmListTest, OneShotShelvingLastsUntilTheAlarmReturnsToNormal) {
    select("CoolantHigh");
    QTest::keyClick(list->view(), Qt::Key_S);  // S opens the form
    ASSERT_TRUE(list->form()->isVisible());
    list->duration_box()->setCurrentIndex(0);
    QTest::keyClicks(list->reason_field(), "known: uphill test");
    QTest::mouseClick(list->confirm_button(), Qt::LeftButton);
    apply();
    EXPECT_EQ(demo.view("CoolantHigh").shelve, runtime::alarms::ShelveKind::OneShot);
    show_group(Group::Shelved);
    EXPECT_EQ(cell("CoolantHigh", AlarmTableModel::ShelvedUntil), "until it returns to normal");
    EXPECT_EQ(cell("CoolantHigh", AlarmTableModel::Note), "tester: known: uphill test");
}

TEST_F(AlarmListTest, RemoveFromServiceWithAReasonAndReturn) {
    select("CoolantRisingFast");
    QTest::mouseClick(list->remove_button(), Qt::LeftButton);
    ASSERT_TRUE(list->form()->isVisible());
    EXPECT_FALSE(list->duration_box()->isVisible());  // no duration for maintenance
    QTest::keyClicks(list->reason_field(), "sensor recalibration");
    QTest::mouseClick(list->confirm_button(), Qt::LeftButton);
    apply();
    EXPECT_EQ(demo.view("CoolantRisingFast").state, AlarmState::OutOfService);
    EXPECT_EQ(demo.view("CoolantRisingFast").operator_note, "tester: sensor recalibration");
    EXPECT_EQ(listed_set().count("CoolantRisingFast"), 0u);
    show_group(Group::OutOfService);
    EXPECT_EQ(listed(), std::vector<std::string>{"CoolantRisingFast"});
    EXPECT_EQ(cell("CoolantRisingFast", AlarmTableModel::State), "OUT OF SERVICE");

    select("CoolantRisingFast");
    EXPECT_TRUE(list->return_button()->isEnabled());
    QTest::mouseClick(list->return_button(), Qt::LeftButton);
    apply();
    // Its condition has cleared meanwhile (95.6 s), so it returns normal.
    EXPECT_EQ(demo.view("CoolantRisingFast").state, AlarmState::Normal);
    EXPECT_TRUE(listed().empty());
}

TEST_F(AlarmListTest, TheEnginesRejectionIsShownInTheDock) {
    EXPECT_FALSE(list->rejection_label()->isVisible());
    select("WheelSpeedDeviation");
    QTest::mouseClick(list->shelve_button(), Qt::LeftButton);
    QTest::keyClicks(list->reason_field(), "long job");
    list->duration_box()->setEditText("9h");  // above [alarms] max_shelve (8h): the engine refuses
    QTest::mouseClick(list->confirm_button(), Qt::LeftButton);
    EXPECT_EQ(demo.feed().commands_sent(), 1u);
    apply();
    EXPECT_EQ(demo.view("WheelSpeedDeviation").state, AlarmState::Unacknowledged);
    EXPECT_EQ(demo.feed().snapshot().commands_rejected, 1u);
    EXPECT_TRUE(list->rejection_label()->isVisible());
    const QString text = list->rejection_label()->text();
    EXPECT_TRUE(text.contains(QString::fromStdString(demo.feed().snapshot().last_rejection)))
        << text.toStdString();
    EXPECT_TRUE(text.contains("WheelSpeedDeviation: cannot shelve")) << text.toStdString();
    save_for_looking(list->grab().toImage(), "alarm_list_rejection");
    EXPECT_TRUE(demo.feed().pending(demo.rule("WheelSpeedDeviation")).isEmpty());
}

TEST_F(AlarmListTest, FiltersByTextPriorityAndState) {
    list->search_field()->setText("coolant");
    EXPECT_EQ(listed_set(),
              (std::set<std::string>{"CoolantHigh", "CoolantOverheat", "CoolantRisingFast"}));
    list->search_field()->setText("WHEEL_SPEED_RR");  // a signal name, any case
    EXPECT_EQ(listed(), std::vector<std::string>{"WheelSpeedDeviation"});
    list->search_field()->setText("overheating");  // in the message
    EXPECT_EQ(listed(), std::vector<std::string>{"CoolantOverheat"});
    list->search_field()->clear();

    list->priority_button(0)->click();  // hide critical
    EXPECT_EQ(listed_set().count("CoolantOverheat"), 0u);
    EXPECT_EQ(listed().size(), 4u);
    list->priority_button(0)->click();
    EXPECT_EQ(listed().size(), 5u);

    select("CoolantHigh");
    QTest::mouseClick(list->ack_button(), Qt::LeftButton);
    apply();
    show_group(Group::Acknowledged);
    EXPECT_EQ(listed(), std::vector<std::string>{"CoolantHigh"});
    show_group(Group::Unacknowledged);
    EXPECT_EQ(listed_set(), (std::set<std::string>{"CoolantOverheat", "CoolantRisingFast",
                                                   "TyrePressureLowRL", "WheelSpeedDeviation"}));
    show_group(Group::Suppressed);
    EXPECT_TRUE(listed().empty());  // the door alarm is suppressed only while the car stands
    show_group(Group::All);
    list->search_field()->setText("door");
    EXPECT_EQ(listed(), std::vector<std::string>{"DoorOpenWhileDriving"});
}

TEST_F(AlarmListTest, SortsByColumnsOwnOrder) {
    // Default: priority, critical first; equal priorities oldest first.
    auto ranks_and_times = [&] {
        std::vector<std::pair<int, std::int64_t>> keys;
        for (auto r : list->listed_rules())
            keys.emplace_back(priority_rank(demo.session().alarms().rules()[r].priority),
                              demo.feed().snapshot().alarms[r].since_ns);
        return keys;
    };
    auto keys = ranks_and_times();
    EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
    EXPECT_EQ(listed().front(), "CoolantOverheat");

    click_header(AlarmTableModel::Alarm);
    auto names = listed();
    EXPECT_TRUE(std::is_sorted(names.begin(), names.end())) << names.front();
    click_header(AlarmTableModel::Alarm);  // again: descending
    names = listed();
    EXPECT_TRUE(std::is_sorted(names.rbegin(), names.rend())) << names.front();

    click_header(AlarmTableModel::Since);
    std::vector<std::int64_t> since;
    for (auto r : list->listed_rules()) since.push_back(demo.feed().snapshot().alarms[r].since_ns);
    EXPECT_TRUE(std::is_sorted(since.begin(), since.end()));
    EXPECT_EQ(listed().front(), "TyrePressureLowRL");  // 54 s, the oldest

    // State order: unacknowledged, returned-unack, acknowledged; the sort follows changes.
    select("CoolantOverheat");
    QTest::mouseClick(list->ack_button(), Qt::LeftButton);
    apply();
    click_header(AlarmTableModel::State);
    EXPECT_EQ(listed().back(), "CoolantOverheat");
    EXPECT_EQ(cell("CoolantRisingFast", AlarmTableModel::State), "RTN UNACK");
    names = listed();
    EXPECT_EQ(names[names.size() - 2], "CoolantRisingFast");
}

TEST_F(AlarmListTest, QuestionableValuesAreMarkedWithASymbolAndText) {
    for (auto r : list->listed_rules())
        EXPECT_FALSE(demo.feed().snapshot().alarms[r].questionable) << name(r);
    // Two seconds without data: every input is overdue, so the alarms keep their state
    // but their values are questionable (and the silent oil sender's alarm raises).
    demo.advance(2 * kS);
    list->refresh();
    int questionable = 0;
    for (auto r : list->listed_rules()) {
        const auto& v = demo.feed().snapshot().alarms[r];
        const QString value = cell(name(r), AlarmTableModel::Value);
        const QString quality = cell(name(r), AlarmTableModel::Quality);
        EXPECT_EQ(value.startsWith("? "), v.questionable) << name(r) << ": " << value.toStdString();
        EXPECT_EQ(quality.startsWith("? questionable"), v.questionable)
            << name(r) << ": " << quality.toStdString();
        questionable += v.questionable ? 1 : 0;
    }
    EXPECT_GE(questionable, 4);
    EXPECT_TRUE(demo.view("CoolantHigh").questionable);
    EXPECT_EQ(demo.view("CoolantHigh").state,
              AlarmState::Unacknowledged);  // never shown as cleared
    EXPECT_EQ(cell("CoolantHigh", AlarmTableModel::Quality), "? questionable: stale");
    expect_matches_golden(list->grab().toImage(), "alarm_list_questionable");
}

class AlarmListFloodTest : public AlarmListTest {
  protected:
    static runtime::Project flood_project() {
        auto p = demo_project();
        p.alarm_settings.flood_start = 3;
        p.alarm_settings.flood_end = 1;
        return p;
    }
    AlarmListFloodTest() : AlarmListTest(flood_project()) {}
};

TEST_F(AlarmListFloodTest, FirstOutIsMarkedDuringAFlood) {
    ASSERT_TRUE(demo.feed().snapshot().kpis.flood);
    int marked = 0;
    for (auto r : list->listed_rules()) {
        const bool first = cell(name(r), AlarmTableModel::Alarm).endsWith("FIRST OUT");
        EXPECT_EQ(first, demo.feed().snapshot().alarms[r].first_out) << name(r);
        marked += first ? 1 : 0;
    }
    EXPECT_EQ(marked, 1);
    EXPECT_EQ(cell("TyrePressureLowRL", AlarmTableModel::Alarm), "TyrePressureLowRL  FIRST OUT");
}

}  // namespace
}  // namespace fovea::runtime::app::gui
