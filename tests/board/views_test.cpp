// Views as the window's tabs (runtime/app/gui/view_tabs.h, view_alarms.h) on
// docs/examples/views.toml, a 3D view of the car and a backdrop view of a plant over one
// simulated session: each tab its own board and camera, the tabs marked by their views'
// unacknowledged alarms, Ctrl+Tab to the most important, and the golden of the tabs with
// an alarm in the view not shown.

#include <gtest/gtest.h>

#include <QKeyEvent>
#include <QTabBar>
#include <QTest>
#include <filesystem>

#include "runtime/app/board/follow_groups.h"
#include "runtime/app/gui/main_window.h"
#include "runtime/app/gui/project_editor.h"
#include "runtime/app/gui/view_alarms.h"
#include "runtime/app/gui/view_tabs.h"
#include "runtime/app/gui/window_setup.h"
#include "runtime/view_boards.h"
#include "tests/board/board_fixture.h"

namespace fovea::runtime::app::board {
namespace {

namespace fs = std::filesystem;
using namespace board_fixture;
using models::AlarmPriority;

const runtime::Project& views_project() {
    static const runtime::Project project = [] {
        auto p = runtime::load_project(fs::path(FOVEA_SOURCE_DIR) / "docs/examples/views.toml");
        if (!p) throw std::runtime_error(p.error().str());
        return std::move(*p);
    }();
    return project;
}

std::vector<BoardView*> boards_for(runtime::SessionView& session) {
    application();
    std::vector<BoardView*> boards;
    for (const auto& view : runtime::view_boards(session.project())) {
        auto content = build_board_content(session.project(), view, session.registry());
        if (!content) throw std::runtime_error(content.error().str());
        boards.push_back(new BoardView(session, std::move(*content)));
    }
    return boards;
}

TEST(Views, EachViewIsABoardOfItsGroupsOverItsOwnPicture) {
    auto session = simulated_until(views_project(), 5 * kS);
    const auto boards = boards_for(*session);
    gui::ViewTabs tabs(boards, {"car", "plant"});
    ASSERT_EQ(tabs.count(), 2);
    const BoardContent& car = boards[0]->content();
    const BoardContent& plant = boards[1]->content();
    EXPECT_EQ(car.view, "car");
    EXPECT_FALSE(car.mesh.edges.empty()) << "the [project] model";
    EXPECT_FALSE(car.backdrop);
    EXPECT_FALSE(car.planar);
    ASSERT_EQ(car.groups.size(), 4u);
    EXPECT_EQ(car.groups[1].name, "tyres");
    EXPECT_EQ(car.groups[1].project_group, 1u);
    EXPECT_TRUE(plant.planar);
    ASSERT_TRUE(plant.backdrop);
    EXPECT_EQ(plant.backdrop->size, QSizeF(640, 400));
    ASSERT_EQ(plant.groups.size(), 3u);
    EXPECT_EQ(plant.groups[0].name, "coolant");
    EXPECT_EQ(plant.groups[0].project_group, 4u) << "the DOI stage's index of the group";
    // Each its own camera: the car's turned by [camera], the plant's straight on.
    EXPECT_FLOAT_EQ(boards[0]->camera().azimuth_deg, 35.0f);
    EXPECT_EQ(boards[1]->camera().projection, models::scene::Projection::Orthographic);
}

// A view's board shows some of the stage's groups: it reads each group's DOI from the
// stage at the group's index in the project (the plant's first group, coolant, is the
// project's fifth), not at its place on the board.
TEST(Views, AViewsBoardTakesTheStagesDoiAtItsGroupsProjectIndex) {
    auto session = simulated_until(views_project(), 90 * kS);
    const auto boards = boards_for(*session);
    gui::ViewTabs tabs(boards, {"car", "plant"});
    for (auto* board : boards) board->render_still(kSize, 1.0, session->engine().data_time());
    const auto stage = session->doi_snapshot();
    ASSERT_TRUE(stage);
    ASSERT_EQ(stage->groups.size(), 7u);
    EXPECT_GT(stage->groups[4], stage->groups[0] + 0.2f) << "the coolant alarm raised coolant";
    EXPECT_FLOAT_EQ(boards[1]->group_doi(0), stage->groups[4]);
    EXPECT_FLOAT_EQ(boards[1]->group_doi(2), stage->groups[6]);
    EXPECT_FLOAT_EQ(boards[0]->group_doi(0), stage->groups[0]);
    EXPECT_FLOAT_EQ(boards[0]->group_doi(1), stage->groups[1]);
}

// At 90 s the car's rear left tyre (TyrePressureLowRL, medium, since ~55 s) and the
// plant's tank (CoolantHigh, high, since ~84 s) are in alarm, neither acknowledged.
TEST(Views, TabsAreMarkedByTheirViewsAlarmsAndCtrlTabGoesToTheMostImportant) {
    auto session = simulated_until(views_project(), 90 * kS);
    auto window = gui::make_main_window(*session);
    ASSERT_TRUE(window);
    gui::ViewTabs* tabs = window->view_tabs();
    ASSERT_NE(tabs, nullptr);
    ASSERT_EQ(tabs->count(), 2);
    EXPECT_EQ(tabs->tabText(0), "car");
    EXPECT_EQ(tabs->tabText(1), "plant");
    EXPECT_EQ(&window->board(), window->boards()[0]);
    window->resize(1600, 900);
    window->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window.get()));
    QTest::qWait(100);  // display ticks: the tabs are marked at every one
    EXPECT_EQ(tabs->tab_alarm(0).priority, AlarmPriority::Medium);
    EXPECT_EQ(tabs->tab_alarm(1).priority, AlarmPriority::High);
    EXPECT_FALSE(tabs->tabIcon(0).isNull());
    EXPECT_FALSE(tabs->tabIcon(1).isNull());
    EXPECT_TRUE(tabs->tabToolTip(1).contains("High")) << tabs->tabToolTip(1).toStdString();

    QTest::keyClick(window.get(), Qt::Key_Tab, Qt::ControlModifier);
    EXPECT_EQ(tabs->currentIndex(), 1) << "the high alarm's view";
    EXPECT_EQ(&window->board(), window->boards()[1]);
    QTest::keyClick(window.get(), Qt::Key_Tab, Qt::ControlModifier);
    EXPECT_EQ(tabs->currentIndex(), 1) << "still the most important";
    QTest::qWait(50);
    EXPECT_GT(window->boards()[1]->frame().instruments.size(), 0u) << "the shown board ticks";
}

TEST(Views, TheTabsWithAnAlarmInTheViewNotShownMatchTheirGolden) {
    auto session = simulated_until(views_project(), 90 * kS);
    const auto boards = boards_for(*session);
    gui::ViewTabs tabs(boards, {"car", "plant"});
    tabs.resize(kSize.width(), kSize.height() + tabs.tabBar()->sizeHint().height());
    tabs.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&tabs));
    tabs.refresh(session->alarm_snapshot().get(), session->alarm_rules());
    BoardView& car = tabs.current_board();
    car.render_still(car.size(), 1.0, session->engine().data_time());
    const QImage image = tabs.grab().toImage();
    expect_matches_golden(image, "views_car_with_plant_alarm");
    EXPECT_EQ(tabs.tab_alarm(1).priority, AlarmPriority::High);
}

// view_alarms(): priority first, then the longer waiting; acknowledged alarms mark no tab;
// a deviation alarm marks only the view of its deciding sensor.
TEST(Views, TheMostImportantViewIsByPriorityThenAge) {
    alarms::Rule tyre, coolant, old_tyre, deviation;
    tyre.priority = AlarmPriority::Medium;
    tyre.signal_ids = {1};
    coolant.priority = AlarmPriority::High;
    coolant.signal_ids = {2};
    old_tyre.priority = AlarmPriority::Medium;
    old_tyre.signal_ids = {3};
    deviation.priority = AlarmPriority::Critical;
    deviation.kind = alarms::AlarmKind::Deviation;
    deviation.signal_ids = {1, 2};
    const std::vector<alarms::Rule> rules{tyre, coolant, old_tyre, deviation};
    const std::vector<std::vector<models::SignalId>> views{{1}, {2}, {3}};
    alarms::AlarmSnapshot snapshot;
    snapshot.alarms.resize(4);
    auto& a = snapshot.alarms;
    a[0] = {.state = alarms::AlarmState::Unacknowledged, .since_ns = 50};
    a[1] = {.state = alarms::AlarmState::Acknowledged, .since_ns = 10};
    a[2] = {.state = alarms::AlarmState::ReturnedUnacknowledged, .since_ns = 20};
    a[3].state = alarms::AlarmState::Normal;
    auto held = gui::view_alarms(views, &snapshot, rules);
    EXPECT_EQ(held[0].priority, AlarmPriority::Medium);
    EXPECT_EQ(held[1].priority, AlarmPriority::None) << "acknowledged";
    EXPECT_EQ(held[2].priority, AlarmPriority::Medium);
    EXPECT_EQ(gui::most_important_view(held), 2u) << "the same priority, waiting longer";

    a[1].state = alarms::AlarmState::Unacknowledged;
    held = gui::view_alarms(views, &snapshot, rules);
    EXPECT_EQ(gui::most_important_view(held), 1u) << "high beats medium, whatever the age";

    a[3] = {.state = alarms::AlarmState::Unacknowledged, .since_ns = 90, .signal = 1};
    held = gui::view_alarms(views, &snapshot, rules);
    EXPECT_EQ(held[0].priority, AlarmPriority::Critical) << "the deciding sensor's view";
    EXPECT_EQ(held[1].priority, AlarmPriority::High) << "not the other sensor's";
    EXPECT_EQ(gui::most_important_view(held), 0u);
    EXPECT_FALSE(gui::most_important_view(gui::view_alarms(views, nullptr, rules)));
}

std::vector<std::string> names_on(const BoardView& board) {
    std::vector<std::string> names;
    for (const auto& g : board.content().groups) names.push_back(g.name);
    return names;
}

const std::vector<std::string>& view_groups(const runtime::Project& p, const std::string& view) {
    return p.views.at(*runtime::find_view(p, view)).groups;
}

// Edits that change the number of groups with [[view]] tables: a deleted group leaves
// every view's list and its tab, a merged one keeps the target's views, and undo puts
// every view back as it was; each tab's board follows.
TEST(Views, DeletedAndMergedGroupsLeaveTheirViewsAndTheTabsFollow) {
    auto session = simulated_until(views_project(), 5 * kS);
    const auto boards = boards_for(*session);
    gui::ViewTabs tabs(boards, {"car", "plant"});
    gui::ProjectEditor editor(session->project());
    editor.on_groups_changed([&](const std::vector<std::string>& touched) {
        for (auto* board : boards)
            follow_groups(*board, editor.project(), session->registry(), touched);
    });
    const runtime::Project& p = editor.project();

    ASSERT_TRUE(editor.remove_group("tyres"));
    EXPECT_EQ(view_groups(p, "car"), (std::vector<std::string>{"wheels", "drive", "transmission"}));
    EXPECT_EQ(names_on(*boards[0]), view_groups(p, "car"));
    EXPECT_EQ(names_on(*boards[1]), (std::vector<std::string>{"coolant", "oil", "pump"}));

    // Across views: the car's drive into the plant's pump.
    ASSERT_TRUE(editor.merge_groups("drive", "pump", session->registry()));
    EXPECT_EQ(view_groups(p, "car"), (std::vector<std::string>{"wheels", "transmission"}));
    EXPECT_EQ(view_groups(p, "plant"), (std::vector<std::string>{"coolant", "oil", "pump"}));
    EXPECT_EQ(names_on(*boards[0]), view_groups(p, "car"));
    EXPECT_EQ(names_on(*boards[1]), view_groups(p, "plant"));
    const auto& pump = p.groups.at(*editor.group_index("pump"));
    // The signal both show (engine_speed) once, the drive's other one after it.
    EXPECT_EQ(pump.signals, (std::vector<std::string>{"engine_speed", "vehicle_speed"}));
    EXPECT_EQ(boards[1]->content().groups[2].signals.size(), pump.signals.size());

    editor.undo_stack().undo();
    editor.undo_stack().undo();
    EXPECT_EQ(p, session->project());
    EXPECT_EQ(names_on(*boards[0]),
              (std::vector<std::string>{"wheels", "tyres", "drive", "transmission"}));
    EXPECT_EQ(names_on(*boards[1]), (std::vector<std::string>{"coolant", "oil", "pump"}));
    EXPECT_EQ(boards[0]->content().groups[1].project_group, 1u) << "the stage's tyres again";
}

TEST(Views, ATabFollowsTheAlarmsOfTheGroupsItShowsAfterADelete) {
    auto session = simulated_until(views_project(), 90 * kS);
    const auto boards = boards_for(*session);
    gui::ViewTabs tabs(boards, {"car", "plant"});
    gui::ProjectEditor editor(session->project());
    editor.on_groups_changed([&](const std::vector<std::string>& touched) {
        for (auto* board : boards)
            follow_groups(*board, editor.project(), session->registry(), touched);
    });
    const auto alarms = session->alarm_snapshot();
    tabs.refresh(alarms.get(), session->alarm_rules());
    ASSERT_EQ(tabs.tab_alarm(0).priority, AlarmPriority::Medium) << "the low tyre";
    ASSERT_TRUE(editor.remove_group("tyres"));
    tabs.refresh(alarms.get(), session->alarm_rules());
    EXPECT_EQ(tabs.tab_alarm(0).priority, AlarmPriority::None) << "no group of the car shows it";
    editor.undo_stack().undo();
    tabs.refresh(alarms.get(), session->alarm_rules());
    EXPECT_EQ(tabs.tab_alarm(0).priority, AlarmPriority::Medium);
}

}  // namespace
}  // namespace fovea::runtime::app::board
