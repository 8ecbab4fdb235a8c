// The replay window on a log of the demo scenario (`fovea sim --out`): the timeline's
// span and alarm marks are the golden journal's; pause holds data time; the next-alarm
// jump shows that alarm; a seek back starts over in a new session, behind the same
// window, whose alarms are those of the earlier time, from an engine checkpoint, in the
// state a straight play to that time has; a looping replay starts over at its end. The
// background scan keeps its checkpoints beside the log, and a new window's first seek starts
// from them.

#include <gtest/gtest.h>

#include <QApplication>
#include <QCheckBox>
#include <QDockWidget>
#include <QProgressBar>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTest>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "layouts/layout_json.h"
#include "runtime/app/board/board_content.h"
#include "runtime/app/board/board_view.h"
#include "runtime/app/gui/alarm_list.h"
#include "runtime/app/gui/main_window.h"
#include "runtime/app/gui/palette.h"
#include "runtime/app/gui/replay_timeline.h"
#include "runtime/app/gui/replay_window.h"
#include "runtime/app/gui/signal_table.h"
#include "runtime/project.h"
#include "runtime/session.h"
#include "runtime/view_boards.h"
#include "tests/support/command.h"
#include "tests/support/files.h"
#include "tests/support/qt_application.h"

namespace fovea::runtime::app::gui {
namespace {

namespace fs = std::filesystem;
constexpr std::int64_t kS = 1'000'000'000;

QApplication& application() {
    static QApplication* app = [] {
        QApplication* a = &fovea::testing::qt_application("replay_window_tests");
        a->setPalette(control_room_palette());
        return a;
    }();
    return *app;
}

// The activation times (state to unack) of the golden journal of the demo scenario.
std::vector<std::int64_t> golden_activations() {
    std::ifstream in(fs::path(FOVEA_SOURCE_DIR) / "tests/alarms/golden/demo_journal.csv");
    std::vector<std::int64_t> out;
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        std::stringstream row(line);
        std::string time, signal, rule, from, to;
        std::getline(row, time, ',');
        std::getline(row, signal, ',');
        std::getline(row, rule, ',');
        std::getline(row, from, ',');
        std::getline(row, to, ',');
        if (to == "unack" && line.find(",activate,") != std::string::npos)
            out.push_back(std::llround(std::stod(time) * 1e9));
    }
    return out;
}

class ReplayWindow : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        temp_ = std::make_unique<fovea::testing::TempDir>("replay_window");
        dir_ = temp_->path();
        const auto sim = testing::run_command(std::string(FOVEA_BIN) + " sim --out " +
                                              (dir_ / "demo.log").string());
        ASSERT_EQ(sim.exit_code, 0) << sim.output;
    }
    static void TearDownTestSuite() { temp_.reset(); }

    void SetUp() override {
        application();
        // Each test's window starts without the checkpoints an earlier window's scan kept
        // (KeptCheckpointsServeTheFirstSeekOfANewWindow uses them on purpose).
        fs::remove(dir_ / "demo.log.fovea-checkpoints");
        controller = demo_window();
        ASSERT_TRUE(controller);
        if (!controller->scanned()) {
            QSignalSpy scanned(controller.get(), &ReplayController::scan_finished);
            ASSERT_TRUE(scanned.wait(30'000)) << "the background scan did not finish";
        }
    }
    void TearDown() override { controller.reset(); }

    // A window replaying the demo log with the demo project, 1280 x 720, shown; null (and a
    // failure) when it cannot be made.
    static std::unique_ptr<ReplayController> demo_window() {
        auto project = runtime::load_project(fs::path(FOVEA_SOURCE_DIR) / "models/demo/demo.toml");
        EXPECT_TRUE(project) << project.error().str();
        if (!project) return nullptr;
        auto window =
            ReplayController::create(std::move(*project), ReplayLogs{{dir_ / "demo.log"}, {}}, 1.0);
        EXPECT_TRUE(window);
        if (!window) return nullptr;
        window->window().resize(1280, 720);
        window->window().show();
        return window;
    }

    // A progress signal's reports: none falling, none above 1, the last 1 (the work done).
    static void expect_progress_to_the_end(const QSignalSpy& progress) {
        ASSERT_GE(progress.count(), 1);
        double before = 0;
        for (const auto& report : progress) {
            const double fraction = report.at(0).toDouble();
            EXPECT_GE(fraction, before);
            EXPECT_LE(fraction, 1.0);
            before = fraction;
        }
        EXPECT_EQ(before, 1.0) << "the last report: the work is done";
    }

    // Processes events until `done` or the timeout; returns done().
    template <class F>
    bool wait_until(F done, std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
        const auto end = std::chrono::steady_clock::now() + timeout;
        while (!done() && std::chrono::steady_clock::now() < end) QTest::qWait(20);
        return done();
    }

    runtime::alarms::AlarmState state_of(const char* rule) {
        auto& alarms = controller->session().alarms();
        const auto index = alarms.find(rule);
        EXPECT_TRUE(index) << rule;
        const auto snapshot = alarms.snapshot();
        return index && snapshot ? snapshot->alarms[*index].state
                                 : runtime::alarms::AlarmState::Normal;
    }

    // The alarm list of the window shows the alarm (in the state group it opens with:
    // those that need attention).
    bool listed(const QString& alarm) {
        const AlarmFilter& rows = controller->window().alarm_list().filter();
        for (int row = 0; row < rows.rowCount(); ++row)
            if (rows.index(row, AlarmTableModel::Alarm).data().toString() == alarm) return true;
        return false;
    }

    static inline std::unique_ptr<fovea::testing::TempDir> temp_;
    static inline fs::path dir_;  // temp_'s
    std::unique_ptr<ReplayController> controller;
};

TEST_F(ReplayWindow, TheTimelineSpansTheLogAndMarksEveryAlarmOfTheJournal) {
    EXPECT_EQ(controller->log_start(), 0);
    EXPECT_EQ(controller->log_end(), 239'999'000'000);
    EXPECT_EQ(controller->alarm_marks(), golden_activations());
    EXPECT_EQ(controller->alarm_marks().size(), 6u);
}

TEST_F(ReplayWindow, PauseHoldsDataTimeAndPlayGoesOn) {
    controller->set_playing(false);
    QTest::qWait(200);  // what was due is processed
    const std::int64_t held = controller->position();
    QTest::qWait(400);
    EXPECT_EQ(controller->position(), held);
    controller->set_speed(20.0);
    controller->set_playing(true);
    EXPECT_TRUE(wait_until([&] { return controller->position() > held + 2 * kS; }));
}

TEST_F(ReplayWindow, NextAlarmJumpsToItAndShowsIt) {
    controller->set_playing(false);
    controller->next_alarm();
    const std::int64_t first = golden_activations().front();  // the tyre, at 54.031 s
    ASSERT_TRUE(wait_until([&] { return controller->position() >= first; }));
    EXPECT_TRUE(wait_until(
        [&] {
            return state_of("TyrePressureLowRL") == runtime::alarms::AlarmState::Unacknowledged;
        },
        std::chrono::seconds(3)))
        << "paused at " << controller->position();
    // Paused at the activation itself: the log sources tell the engine that data time
    // has reached it, so the alarm shows without a later sample.
    EXPECT_EQ(controller->position(), first);
    EXPECT_EQ(state_of("CoolantHigh"), runtime::alarms::AlarmState::Normal);
    QTest::qWait(150);  // a timeline tick
    EXPECT_GE(controller->timeline().track().position(), first);
    // For a person to look at (and the user guide): the window paused at the first alarm.
    const fs::path out = fs::path(FOVEA_BINARY_DIR) / "tests/replay_out";
    fs::create_directories(out);
    EXPECT_TRUE(controller->window().grab().save(
        QString::fromStdString((out / "replay_window.png").string())));
}

TEST_F(ReplayWindow, SeekingBackSwapsTheSessionBehindTheSameWindowWithTheAlarmsOfThatTime) {
    controller->set_playing(false);
    controller->seek(100 * kS);
    ASSERT_TRUE(wait_until([&] { return controller->position() >= 100 * kS - kS / 10; }));
    EXPECT_EQ(state_of("CoolantHigh"), runtime::alarms::AlarmState::Unacknowledged);
    QTest::qWait(100);  // display ticks
    ASSERT_TRUE(listed("CoolantHigh"));
    const MainWindow* before = &controller->window();
    const board::BoardView* board_before = &controller->window().board();
    const QList<QDockWidget*> docks_before = controller->window().findChildren<QDockWidget*>();
    const runtime::Session* session_before = &controller->session();
    QSignalSpy replaced(controller.get(), &ReplayController::session_replaced);
    controller->seek(60 * kS);
    ASSERT_TRUE(replaced.wait(10'000));
    EXPECT_EQ(&controller->window(), before) << "the same window";
    EXPECT_EQ(&controller->window().board(), board_before);
    EXPECT_EQ(controller->window().findChildren<QDockWidget*>(), docks_before);
    EXPECT_NE(&controller->session(), session_before) << "a new session behind it";
    EXPECT_EQ(&controller->window().session(), &controller->session());
    EXPECT_TRUE(controller->window().isVisible());
    ASSERT_TRUE(wait_until([&] { return controller->position() >= 60 * kS - kS / 10; }));
    EXPECT_LT(controller->position(), 61 * kS);
    EXPECT_EQ(state_of("TyrePressureLowRL"), runtime::alarms::AlarmState::Unacknowledged)
        << "raised at 54 s";
    EXPECT_EQ(state_of("CoolantHigh"), runtime::alarms::AlarmState::Normal)
        << "not raised until 83.6 s";
    EXPECT_TRUE(controller->timeline().isVisible()) << "the timeline stays under the board";
    // The window shows the new session: its alarm list has the tyre, not the coolant.
    QTest::qWait(100);  // display ticks
    EXPECT_TRUE(listed("TyrePressureLowRL"));
    EXPECT_FALSE(listed("CoolantHigh")) << "the list reads the new session";
}

TEST_F(ReplayWindow, ASeekBackKeepsPinsBlurOverlayAndCameraAndThePinsReachTheNewSession) {
    controller->set_playing(false);
    controller->seek(100 * kS);
    ASSERT_TRUE(wait_until([&] { return controller->position() >= 100 * kS - kS / 10; }));
    MainWindow& window = controller->window();
    window.signal_browser().table().set_pinned(models::SignalId{2}, true);
    window.signal_browser().table().set_pinned(models::SignalId{5}, true);
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
    QTest::keyClick(&window, Qt::Key_F9);   // blur the context
    QTest::keyClick(&window, Qt::Key_F12);  // the debug overlay
    ASSERT_TRUE(window.board().context_blur());
    ASSERT_TRUE(window.board().debug_overlay());
    window.board().camera().orbit(20.0f, 10.0f);
    const float azimuth = window.board().camera().azimuth_deg;
    QSignalSpy replaced(controller.get(), &ReplayController::session_replaced);
    controller->seek(60 * kS);
    ASSERT_TRUE(replaced.wait(10'000));
    EXPECT_EQ(window.signal_browser().table().pins(),
              (std::set<models::SignalId>{models::SignalId{2}, models::SignalId{5}}));
    EXPECT_TRUE(window.board().context_blur());
    EXPECT_TRUE(window.board().debug_overlay());
    EXPECT_FALSE(window.control_room_mode());
    EXPECT_FLOAT_EQ(window.board().camera().azimuth_deg, azimuth);
    // The board posts its pins to the new session's DOI stage, which steps while the
    // replay rushes to 60 s: the pinned signals are in full focus there.
    ASSERT_TRUE(wait_until([&] { return controller->position() >= 60 * kS - kS / 10; }));
    const auto doi = controller->session().doi_snapshot();
    ASSERT_TRUE(doi);
    ASSERT_GT(doi->signals.size(), 5u);
    EXPECT_FLOAT_EQ(doi->signals[2], 1.0f);
    EXPECT_FLOAT_EQ(doi->signals[5], 1.0f);
}

// What a session shows at its data time, as text: alarm states and KPIs, DOI, each
// signal's last minute of history, and the board laid out as `render --layout` writes it.
std::string shown_state(runtime::Session& session) {
    std::string text;
    const auto alarms = session.alarm_snapshot();
    text += "alarms at " + std::to_string(alarms->t_ns) + "\n";
    for (const auto& v : alarms->alarms)
        text += std::to_string(static_cast<int>(v.state)) + " " + std::to_string(v.since_ns) + " " +
                std::to_string(v.value) + " " + std::to_string(v.annunciations) + "\n";
    text += "annunciated " + std::to_string(alarms->kpis.annunciated) + "\n";
    const auto doi = session.doi_snapshot();
    text += "doi at " + std::to_string(doi->t_ns) + "\n";
    for (float v : doi->signals) text += std::to_string(v) + " ";
    for (float v : doi->groups) text += std::to_string(v) + " ";
    const std::int64_t now = session.engine().data_time();
    std::vector<models::Sample> window;
    for (models::SignalId id = 0; id < session.registry().size(); ++id) {
        session.model().history(id).read_window(now - 60 * kS, now, window);
        text += "\n" + std::to_string(id) + ": " + std::to_string(window.size());
        if (!window.empty())
            text += " " + std::to_string(window.front().t_ns) + " " +
                    std::to_string(window.back().value);
    }
    auto content = board::build_board_content(
        session.project(), runtime::view_boards(session.project())[0], session.registry());
    EXPECT_TRUE(content) << (content ? "" : content.error().str());
    board::BoardView view(session, std::move(*content));
    (void)view.render_still(QSize(1280, 720), 1.0, now);
    return text + "\n" + layouts::layout_json(view.frame(), view.layout_groups());
}

TEST_F(ReplayWindow, ASeekBackRestoresACheckpointInTheStateOfAStraightPlay) {
    controller->set_playing(false);
    controller->seek(150 * kS);
    ASSERT_TRUE(wait_until([&] { return controller->position() >= 150 * kS; }));
    EXPECT_FALSE(controller->restored_from());
    QSignalSpy replaced(controller.get(), &ReplayController::session_replaced);
    controller->seek(100 * kS);
    ASSERT_TRUE(replaced.wait(10'000));
    ASSERT_TRUE(controller->restored_from()) << "from a checkpoint, not from the log's start";
    EXPECT_EQ(*controller->restored_from(), 90 * kS)
        << "the latest one taken at least the DOI's settling time (6.1 s) before";
    ASSERT_TRUE(wait_until([&] { return controller->position() >= 100 * kS; }));
    QTest::qWait(300);  // the paused replay's marks reach the engine
    ASSERT_EQ(controller->position(), 100 * kS);

    // The same project played straight to 100 s in a window of its own (without the
    // checkpoints this window's scan kept, which its seek ahead would restore).
    fs::remove(dir_ / "demo.log.fovea-checkpoints");
    auto straight = demo_window();
    ASSERT_TRUE(straight);
    straight->set_playing(false);
    straight->seek(100 * kS);
    ASSERT_TRUE(wait_until([&] { return straight->position() >= 100 * kS; }));
    QTest::qWait(300);
    ASSERT_EQ(straight->position(), 100 * kS);
    EXPECT_FALSE(straight->restored_from());
    const std::string restored = shown_state(controller->session());
    EXPECT_NE(restored.find("\"instruments\""), std::string::npos) << restored;
    EXPECT_EQ(restored, shown_state(straight->session()));
}

TEST_F(ReplayWindow, ALoopingReplayStartsOverAtItsEnd) {
    controller->timeline().findChild<QCheckBox*>()->setChecked(true);
    QSignalSpy replaced(controller.get(), &ReplayController::session_replaced);
    controller->set_speed(10.0);
    controller->seek(controller->log_end() - kS);  // a tenth of a second from the end
    ASSERT_TRUE(replaced.wait(20'000)) << "no restart at the end";
    QTest::qWait(300);
    EXPECT_LT(controller->position(), 60 * kS) << "the new replay plays from the start at 10x";
}

// A window on a log without an index builds one on the scan's thread, with a progress bar
// in the status bar: the GUI thread takes its reports (queued to it) while the index
// builds, and the bar goes once the scan is done. The suite's first window kept the
// index beside the log; without it, this one builds it again.
TEST_F(ReplayWindow, BuildingTheIndexShowsItsProgressInTheStatusBar) {
    controller.reset();
    ASSERT_TRUE(fs::remove(dir_ / "demo.log.fovea-index"));
    controller = demo_window();
    ASSERT_TRUE(controller);
    QSignalSpy progress(controller.get(), &ReplayController::index_progress);
    // For a person to look at: the window at the first report, its bar in the status bar.
    const fs::path out = fs::path(FOVEA_BINARY_DIR) / "tests/replay_out";
    fs::create_directories(out);
    bool grabbed = false;
    QObject::connect(controller.get(), &ReplayController::index_progress, [&] {
        if (grabbed) return;
        grabbed = controller->window().grab().save(
            QString::fromStdString((out / "replay_window_indexing.png").string()));
    });
    QSignalSpy scanned(controller.get(), &ReplayController::scan_finished);
    ASSERT_TRUE(scanned.wait(30'000)) << "the background scan did not finish";
    expect_progress_to_the_end(progress);
    EXPECT_TRUE(grabbed);
    auto* bar = controller->window().statusBar()->findChild<QProgressBar*>("index progress");
    ASSERT_TRUE(bar);
    EXPECT_EQ(bar->value(), 1000);
    EXPECT_FALSE(bar->isVisible()) << "gone once the scan is done";
    EXPECT_TRUE(fs::exists(dir_ / "demo.log.fovea-index"));
}

// The scan's full-speed replay of the log reports how far it is, queued to the GUI
// thread, which takes the reports while the scan plays (its event loop runs meanwhile);
// the status bar's bar shows them and goes once the scan is done.
TEST_F(ReplayWindow, TheScansReplayShowsItsProgressInTheStatusBar) {
    controller.reset();
    controller = demo_window();
    ASSERT_TRUE(controller);
    QSignalSpy progress(controller.get(), &ReplayController::scan_progress);
    const fs::path out = fs::path(FOVEA_BINARY_DIR) / "tests/replay_out";
    fs::create_directories(out);
    bool grabbed = false;
    QObject::connect(controller.get(), &ReplayController::scan_progress, [&](double fraction) {
        if (grabbed || fraction >= 1.0) return;
        grabbed = controller->window().grab().save(
            QString::fromStdString((out / "replay_window_scanning.png").string()));
    });
    QSignalSpy scanned(controller.get(), &ReplayController::scan_finished);
    ASSERT_TRUE(scanned.wait(30'000)) << "the background scan did not finish";
    expect_progress_to_the_end(progress);
    auto* bar = controller->window().statusBar()->findChild<QProgressBar*>("scan progress");
    ASSERT_TRUE(bar);
    EXPECT_EQ(bar->value(), 1000);
    EXPECT_EQ(bar->format(), "scanning the log: %p%");
    EXPECT_FALSE(bar->isVisible()) << "gone once the scan is done";
}

// The scan of the first window kept its checkpoints beside the log; a second window loads
// them before its own scan plays, and its first seek, far ahead, restores the latest one at
// least the history window before the target instead of playing up to it: in the state a
// straight play to that time has.
TEST_F(ReplayWindow, KeptCheckpointsServeTheFirstSeekOfANewWindow) {
    ASSERT_TRUE(fs::exists(dir_ / "demo.log.fovea-checkpoints")) << "the scan keeps them";
    controller->set_playing(false);
    controller->seek(200 * kS);
    ASSERT_TRUE(wait_until([&] { return controller->position() >= 200 * kS; }));
    EXPECT_FALSE(controller->restored_from()) << "this window had none ahead: it played there";

    auto second = demo_window();
    ASSERT_TRUE(second);
    QSignalSpy loaded(second.get(), &ReplayController::kept_checkpoints_loaded);
    second->set_playing(false);
    ASSERT_TRUE(loaded.wait(20'000)) << "the kept checkpoints were not loaded";
    EXPECT_GE(loaded.front().front().toInt(), 23) << "every 10 s of the 4-minute log";
    QSignalSpy replaced(second.get(), &ReplayController::session_replaced);
    second->seek(200 * kS);
    ASSERT_TRUE(replaced.wait(10'000)) << "a seek ahead past kept checkpoints restores one";
    ASSERT_TRUE(second->restored_from());
    EXPECT_EQ(*second->restored_from(), 140 * kS)
        << "the latest one at least the history window (60 s) before the target";
    ASSERT_TRUE(wait_until([&] { return second->position() >= 200 * kS; }));
    QTest::qWait(300);  // the paused replays' marks reach their engines
    ASSERT_EQ(second->position(), 200 * kS);
    ASSERT_EQ(controller->position(), 200 * kS);
    const std::string restored = shown_state(second->session());
    EXPECT_NE(restored.find("\"instruments\""), std::string::npos) << restored;
    EXPECT_EQ(restored, shown_state(controller->session()));
}

}  // namespace
}  // namespace fovea::runtime::app::gui
