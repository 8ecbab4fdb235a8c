// The Explore docks on a real NMEA 2000 log (canboat's candumpSample3,
// decoded with canboat's DBC; tests/data/explore/autopilot.toml with two groups added):
// the dock's items are those `fovea explore --items` writes for the same log, the
// timeline shows the brush's focused intervals (`fovea explore --intervals`) and the
// Ctrl+Shift jumps land on their starts, and the brushed signal's group gains DOI on
// the board only while the replay cursor is inside an interval. The live window's dock
// reads the session's history: after the log went through a session, its items are
// the log's.

#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QListWidget>
#include <QPushButton>
#include <QSignalSpy>
#include <QTest>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stop_token>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "adapters/replay/sample_log_format.h"
#include "instruments/explore/brush.h"
#include "instruments/explore/panel/explore_view.h"
#include "runtime/app/board/board_view.h"
#include "runtime/app/explore_items.h"
#include "runtime/app/gui/explore_dock.h"
#include "runtime/app/gui/main_window.h"
#include "runtime/app/gui/palette.h"
#include "runtime/app/gui/replay_timeline.h"
#include "runtime/app/gui/replay_window.h"
#include "runtime/app/gui/window_setup.h"
#include "runtime/app/headless_run.h"
#include "runtime/app/history_items.h"
#include "runtime/project.h"
#include "runtime/session.h"
#include "tests/support/command.h"
#include "tests/support/files.h"
#include "tests/support/qt_application.h"

namespace fovea::runtime::app::gui {
namespace {

namespace fs = std::filesystem;
namespace explore = instruments::explore;

const std::string kData = std::string(FOVEA_SOURCE_DIR) + "/tests/data/";
const std::string kLog = kData + "can/logs/canboat__candumpSample3.txt";
constexpr const char* kBrush = "range(rate, -1, -0.002)";  // turning to port, sharp

QApplication& application() {
    static QApplication* app = [] {
        QApplication* a = &fovea::testing::qt_application("replay_explore_tests");
        a->setPalette(control_room_palette());
        return a;
    }();
    return *app;
}

// tests/data/explore/autopilot.toml with its DBC found from anywhere and a board of two
// groups: the turn rate, and roll with pitch.
std::string project_text() {
    std::string text = fovea::testing::read_file(kData + "explore/autopilot.toml");
    const std::string dbc = "\"../can/dbc/canboat__canboat.dbc\"";
    text.replace(text.find(dbc), dbc.size(), "\"" + kData + "can/dbc/canboat__canboat.dbc\"");
    return text + R"toml(
[[group]]
name = "turn"
signals = ["rate"]

[[group]]
name = "attitude"
signals = ["roll", "pitch"]
)toml";
}

// `fovea explore` on the same log, as a user runs it.
std::string headless(const std::string& args) {
    const auto r = fovea::testing::run_command(
        std::string(FOVEA_BIN) + " explore " + kData + "explore/autopilot.toml --log " + kLog +
            " --signals rate --brush '" + kBrush + "' " + args,
        fovea::testing::Stderr::Dropped);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return r.output;
}

std::int64_t seconds_to_ns(const std::string& text) {
    const auto dot = text.find('.');
    return std::stoll(text.substr(0, dot)) * 1'000'000'000 +
           std::stoll((text.substr(dot + 1) + "000000000").substr(0, 9));
}

class ReplayExplore : public ::testing::Test {
  protected:
    void SetUp() override {
        application();
        dir_ = std::make_unique<fovea::testing::TempDir>("replay_explore");
        std::ofstream(dir_->path() / "autopilot.toml") << project_text();
        auto project = runtime::load_project(dir_->path() / "autopilot.toml");
        ASSERT_TRUE(project) << project.error().str();
        // A copy: the window's scan keeps the log's index beside it, never in tests/data.
        const auto log = dir_->path() / std::filesystem::path(kLog).filename();
        std::filesystem::copy_file(kLog, log);
        controller = ReplayController::create(std::move(*project), ReplayLogs{{log}, {}, {}}, 1.0);
        ASSERT_TRUE(controller);
        controller->set_playing(false);
        controller->window().resize(1400, 900);
        controller->window().show();
        ASSERT_TRUE(QTest::qWaitForWindowExposed(&controller->window()));
        if (!controller->scanned()) {
            QSignalSpy scanned(controller.get(), &ReplayController::scan_finished);
            ASSERT_TRUE(scanned.wait(30'000)) << "the background scan did not finish";
        }
    }
    void TearDown() override { controller.reset(); }

    template <class F>
    bool wait_until(F done, std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
        const auto end = std::chrono::steady_clock::now() + timeout;
        while (!done() && std::chrono::steady_clock::now() < end) QTest::qWait(20);
        return done();
    }

    QDockWidget& explore_dock_widget() {
        auto* dock = qobject_cast<QDockWidget*>(controller->explore_dock().parentWidget());
        EXPECT_NE(dock, nullptr);
        return *dock;
    }

    // Shows the dock (View > Explore), explores `signals` with kBrush current, and waits
    // for the items.
    void explore_rate(const std::vector<std::string>& signals) {
        ExploreDock& dock = controller->explore_dock();
        EXPECT_FALSE(explore_dock_widget().isVisible()) << "hidden until asked for";
        dock.set_chosen_signals(signals);
        QSignalSpy built(&dock, &ExploreDock::items_built);
        explore_dock_widget().toggleViewAction()->trigger();
        ASSERT_TRUE(built.wait(30'000)) << dock.status_text().toStdString();
        auto brush = explore::parse_brush(kBrush);
        ASSERT_TRUE(brush);
        dock.view().set_brushes({{"port", std::move(*brush)}}, 0);
        ASSERT_FALSE(dock.view().doi().empty());
    }

    std::size_t group_index(const std::string& name) {
        const auto& groups = controller->window().board().content().groups;
        for (std::size_t g = 0; g < groups.size(); ++g)
            if (groups[g].name == name) return g;
        ADD_FAILURE() << "no group " << name;
        return 0;
    }

    std::unique_ptr<fovea::testing::TempDir> dir_;
    std::unique_ptr<ReplayController> controller;
};

TEST_F(ReplayExplore, TheDockStartsWithTheBrushesSignalsAndBuildsTheHeadlessItems) {
    ExploreDock& dock = controller->explore_dock();
    // autopilot.toml's brushes name rate, roll and pitch: those are the first axes.
    auto chosen = dock.chosen_signals();
    std::sort(chosen.begin(), chosen.end());
    EXPECT_EQ(chosen, (std::vector<std::string>{"pitch", "rate", "roll"}));
    EXPECT_EQ(dock.view().brushes().size(), 3u);
    explore_rate({"rate"});
    const auto items = dock.items();
    ASSERT_TRUE(items);
    const auto doi = dock.view().doi();
    fmt::memory_buffer csv;
    fmt::format_to(std::back_inserter(csv), "time,doi\n");
    for (std::size_t i = 0; i < items->size(); ++i) {
        adapters::replay::append_seconds(csv, items->time(i));
        fmt::format_to(std::back_inserter(csv), ",{}\n", doi[i]);
    }
    EXPECT_EQ(fmt::to_string(csv), headless("--items -"));
    EXPECT_EQ(items->size(), 174u);
}

TEST_F(ReplayExplore, TheTimelineShowsTheIntervalsAndTheJumpsLandOnTheirStarts) {
    explore_rate({"rate"});
    // from,to,doi_max rows of `fovea explore --intervals`.
    std::vector<TimelineTrack::Span> expected;
    std::stringstream rows(headless("--intervals"));
    std::string line;
    std::getline(rows, line);
    while (std::getline(rows, line)) {
        const auto comma = line.find(',');
        expected.push_back(
            {seconds_to_ns(line.substr(0, comma)),
             seconds_to_ns(line.substr(comma + 1, line.find(',', comma + 1) - comma - 1))});
    }
    ASSERT_EQ(expected.size(), 3u);
    const auto& shown = controller->timeline().track().intervals();
    ASSERT_EQ(shown.size(), expected.size());
    for (std::size_t i = 0; i < shown.size(); ++i) {
        EXPECT_EQ(shown[i].from_ns, expected[i].from_ns) << i;
        EXPECT_EQ(shown[i].to_ns, expected[i].to_ns) << i;
    }

    QWidget& window = controller->window();
    auto jump_lands_on = [&](Qt::Key key, std::int64_t start) {
        QTest::keyClick(&window, key, Qt::ControlModifier | Qt::ShiftModifier);
        return wait_until([&] { return controller->position() == start; });
    };
    EXPECT_TRUE(jump_lands_on(Qt::Key_Right, expected[0].from_ns)) << controller->position();
    EXPECT_TRUE(jump_lands_on(Qt::Key_Right, expected[1].from_ns)) << controller->position();
    EXPECT_TRUE(jump_lands_on(Qt::Key_Right, expected[2].from_ns)) << controller->position();
    // Back: a fresh replay of the log fast-forwarded there.
    EXPECT_TRUE(jump_lands_on(Qt::Key_Left, expected[1].from_ns)) << controller->position();
    // Ctrl alone is still the alarm jump: this log raises none, so it stays.
    QTest::keyClick(&window, Qt::Key_Right, Qt::ControlModifier);
    QTest::qWait(300);
    EXPECT_EQ(controller->position(), expected[1].from_ns);
}

TEST_F(ReplayExplore, TheBrushedGroupGainsDoiOnlyWhileTheCursorIsInAnInterval) {
    explore_rate({"rate", "roll", "pitch"});
    const std::size_t turn = group_index("turn"), attitude = group_index("attitude");
    board::BoardView& board = controller->window().board();
    QTest::qWait(300);  // display ticks at the log's start, before any interval
    const float turn_before = board.group_doi(turn);
    EXPECT_LT(turn_before, 0.9f);
    const auto intervals = controller->explore_dock().intervals();
    ASSERT_FALSE(intervals.empty());
    controller->seek(intervals.front().from_ns);
    ASSERT_TRUE(wait_until([&] { return controller->position() == intervals.front().from_ns; }));
    EXPECT_TRUE(wait_until([&] { return board.group_doi(turn) > 0.99f; }, std::chrono::seconds(3)))
        << board.group_doi(turn);
    EXPECT_LT(board.group_doi(attitude), 0.9f) << "roll and pitch are not brushed";
    // For a person to look at (docs/images/replay-explore.png): the dock with its brush,
    // the band on the timeline, the turn gauge grown on the board.
    ASSERT_TRUE(wait_until([&] { return controller->explore_dock().view().settled(); }));
    QTest::qWait(300);  // a few display ticks: the board's layout follows the DOI
    const fs::path out = fs::path(FOVEA_BINARY_DIR) / "tests/replay_out";
    fs::create_directories(out);
    EXPECT_TRUE(controller->window().grab().save(
        QString::fromStdString((out / "replay_explore.png").string())));
    // Played on past the interval's end: the pin goes with it and the DOI falls as data
    // time moves on (the DOI stage steps on data time; paused, it would hold).
    const std::int64_t after = intervals.front().to_ns + 2'500'000'000;
    ASSERT_LT(after, intervals[1].from_ns);
    controller->set_speed(5.0);
    controller->set_playing(true);
    ASSERT_TRUE(wait_until([&] { return controller->position() >= after; }));
    // Still playing, short of the next interval: on a loaded machine the DOI stage's data
    // time lags the cursor (seen: 0.103 three seconds after pausing at `after`).
    const std::int64_t before_next = intervals[1].from_ns - 500'000'000;
    wait_until([&] {
        return board.group_doi(turn) < turn_before + 0.1f || controller->position() >= before_next;
    });
    controller->set_playing(false);
    EXPECT_LT(board.group_doi(turn), turn_before + 0.1f) << " at " << controller->position();
    EXPECT_LT(controller->position(), intervals[1].from_ns);
    // With the dock hidden the brush leaves the board alone, inside an interval too.
    explore_dock_widget().toggleViewAction()->trigger();
    controller->seek(intervals[1].from_ns);
    ASSERT_TRUE(wait_until([&] { return controller->position() == intervals[1].from_ns; }));
    QTest::qWait(300);
    EXPECT_LT(board.group_doi(turn), 0.9f);
}

// Paused, the DOI stage takes no step after a seek's rush: the rush must step it with the
// brush as it is at the seek's target. Out of an interval (ahead in place, or back by a
// new session) the brushed group's DOI, the stage's and its level are what they are at
// that time without the brush; into one they are raised, the stage's too.
TEST_F(ReplayExplore, APausedSeekOutOfAnIntervalDropsTheBrushedGroupAndOneIntoItRaisesIt) {
    board::BoardView& board = controller->window().board();
    const std::size_t turn = group_index("turn");
    const std::size_t stage_turn = board.content().groups[turn].project_group;
    const auto stage_doi = [&] {
        const auto snapshot = controller->session().doi_snapshot();
        return snapshot && stage_turn < snapshot->groups.size() ? snapshot->groups[stage_turn]
                                                                : -1.0f;
    };
    const auto level = [&] { return board.frame().instruments[turn].level; };
    const auto seek_to = [&](std::int64_t t) {
        controller->seek(t);
        const bool reached = wait_until([&] { return controller->position() == t; });
        QTest::qWait(300);  // display ticks: the board's layout follows its DOI
        return reached;
    };
    // 4.3 s after the first interval's end, 1.1 s before the second's start.
    const std::int64_t outside = 1'502'984'876'000'000'000;
    // Without the brush (the dock not shown yet).
    ASSERT_TRUE(seek_to(outside)) << controller->position();
    const float screen_alone = board.group_doi(turn), stage_alone = stage_doi();
    const int level_alone = level();
    ASSERT_GE(stage_alone, 0.0f);

    explore_rate({"rate"});
    const auto intervals = controller->explore_dock().intervals();
    ASSERT_EQ(intervals.size(), 3u);
    ASSERT_GT(outside, intervals[0].to_ns);
    ASSERT_LT(outside, intervals[1].from_ns);
    const auto expect_alone = [&](const char* how) {
        EXPECT_NEAR(stage_doi(), stage_alone, 0.01f) << how;
        EXPECT_NEAR(board.group_doi(turn), screen_alone, 0.01f) << how;
        EXPECT_EQ(level(), level_alone) << how;
    };
    // Into the first interval, back by a new session.
    ASSERT_TRUE(seek_to(intervals[0].from_ns)) << controller->position();
    EXPECT_GT(stage_doi(), 0.99f);
    EXPECT_GT(board.group_doi(turn), 0.99f);
    const int level_brushed = level();
    EXPECT_GT(level_brushed, level_alone);
    // Out of it ahead, in place.
    ASSERT_TRUE(seek_to(outside)) << controller->position();
    expect_alone("ahead out of an interval");
    // Into the second interval ahead, in place.
    ASSERT_TRUE(seek_to(intervals[1].from_ns)) << controller->position();
    EXPECT_GT(stage_doi(), 0.99f) << "ahead into an interval";
    EXPECT_GT(board.group_doi(turn), 0.99f);
    EXPECT_EQ(level(), level_brushed);
    // Out of it back, by a new session.
    ASSERT_TRUE(seek_to(outside)) << controller->position();
    expect_alone("back out of an interval");
}

// The live source: the same log pushed through a session at full speed, its rings then
// hold what a live bus would have left; the items read from them are the log's.
TEST(HistoryExplore, TheLiveDocksItemsAreTheHistorysResampled) {
    application();
    const fovea::testing::TempDir dir("history_explore");
    std::ofstream(dir.path() / "autopilot.toml") << project_text();
    auto project = runtime::load_project(dir.path() / "autopilot.toml");
    ASSERT_TRUE(project) << project.error().str();
    const ReplayLogs logs{{kLog}, {}, {}};
    auto made = make_replay(*project, logs, nullptr);
    ASSERT_TRUE(made) << made.error().str();
    runtime::Session& session = *made->session;
    run_session(session, {});
    const std::vector<std::string> signals{"rate", "roll"};
    constexpr std::int64_t kPeriod = 100'000'000;
    const auto history = history_items(session, signals, kPeriod);
    ASSERT_TRUE(history) << history.error();
    auto fresh = runtime::Session::create(*project, {.sources_from_logs = true});
    ASSERT_TRUE(fresh);
    const auto replayed = replay_items(std::move(*fresh), logs, signals, kPeriod, false);
    ASSERT_TRUE(replayed) << replayed.error();
    const explore::ItemTable& expected = replayed->table;
    ASSERT_GT(expected.size(), 100u);
    auto same_items = [&](const explore::ItemTable& table) {
        EXPECT_EQ(table.size(), expected.size());
        if (table.size() != expected.size()) return;
        for (std::size_t i = 0; i < table.size(); ++i) {
            ASSERT_EQ(table.time(i), expected.time(i)) << i;
            for (std::size_t c = 0; c < table.column_count(); ++c)
                ASSERT_EQ(table.column(c)[i], expected.column(c)[i]) << i << " " << c;
        }
    };
    same_items(*history);
    EXPECT_FALSE(history_items(session, {"no_such_signal"}, kPeriod));

    // The window's dock (View > Explore) builds the same from the history when shown.
    auto window = make_main_window(session);
    ASSERT_TRUE(window);
    ExploreDock* dock = add_history_explore_dock(*window);
    dock->set_chosen_signals(signals);
    window->show();
    auto* dock_widget = qobject_cast<QDockWidget*>(dock->parentWidget());
    ASSERT_TRUE(dock_widget);
    EXPECT_FALSE(dock_widget->isVisible());
    QSignalSpy built(dock, &ExploreDock::items_built);
    dock_widget->toggleViewAction()->trigger();
    ASSERT_TRUE(built.wait(30'000)) << dock->status_text().toStdString();
    ASSERT_TRUE(dock->items());
    same_items(*dock->items());
    dock->refresh_button().click();  // Refresh: built again (the history has not moved)
    ASSERT_TRUE(built.wait(30'000));
    same_items(*dock->items());
    window.reset();
    session.stop();
}

// The log 400 times over, each copy 20 s after the last (~950 k lines): a build of its
// items takes a while, however fast the machine.
fs::path long_log(const fs::path& dir) {
    const fs::path out = dir / "long.log";
    std::ifstream in(kLog);
    std::vector<std::pair<double, std::string>> lines;
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] != '(') continue;
        const auto close = line.find(')');
        lines.emplace_back(std::stod(line.substr(1, close - 1)), line.substr(close + 1));
    }
    std::ofstream log(out);
    for (int copy = 0; copy < 400; ++copy)
        for (const auto& [t, rest] : lines)
            log << fmt::format("({:.6f}){}\n", t + 20.0 * copy, rest);
    return out;
}

// A build stopped before it starts ends at once, cancelled, with no items.
TEST(ExploreBuild, AStoppedBuildEndsCancelled) {
    const fovea::testing::TempDir dir("explore_cancel");
    std::ofstream(dir.path() / "autopilot.toml") << project_text();
    auto project = runtime::load_project(dir.path() / "autopilot.toml");
    ASSERT_TRUE(project) << project.error().str();
    auto session = runtime::Session::create(*project, {.sources_from_logs = true});
    ASSERT_TRUE(session);
    std::stop_source stop;
    stop.request_stop();
    const auto items = replay_items(std::move(*session), ReplayLogs{{long_log(dir.path())}, {}, {}},
                                    {"rate"}, 100'000'000, false, stop.get_token());
    ASSERT_FALSE(items);
    EXPECT_EQ(items.error(), kCancelled);
}

// Closing the replay window while the dock builds the items of a long log does not wait
// for the build (a generous bound: the build alone takes longer on this log).
TEST(ExploreBuild, ClosingTheWindowStopsTheBuild) {
    application();
    const fovea::testing::TempDir dir("explore_close");
    std::ofstream(dir.path() / "autopilot.toml") << project_text();
    auto project = runtime::load_project(dir.path() / "autopilot.toml");
    ASSERT_TRUE(project) << project.error().str();
    auto controller = ReplayController::create(std::move(*project),
                                               ReplayLogs{{long_log(dir.path())}, {}, {}}, 1.0);
    ASSERT_TRUE(controller);
    controller->set_playing(false);
    controller->window().show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&controller->window()));
    if (!controller->scanned()) {  // the window's own scan of the log, joined on close
        QSignalSpy scanned(controller.get(), &ReplayController::scan_finished);
        ASSERT_TRUE(scanned.wait(60'000)) << "the background scan did not finish";
    }
    ExploreDock& dock = controller->explore_dock();
    dock.set_chosen_signals({"rate", "roll"});
    auto* dock_widget = qobject_cast<QDockWidget*>(dock.parentWidget());
    ASSERT_TRUE(dock_widget);
    dock_widget->toggleViewAction()->trigger();
    QTest::qWait(100);
    ASSERT_TRUE(dock.building()) << "the build of the long log ended in 100 ms";
    const auto start = std::chrono::steady_clock::now();
    controller.reset();
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

}  // namespace
}  // namespace fovea::runtime::app::gui
