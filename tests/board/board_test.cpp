// The board as the operator sees it: the demo scenario at full speed up to a data time,
// then the board laid out and painted through the same code as the window.

#include <gtest/gtest.h>

#include <QAbstractItemModel>
#include <QApplication>
#include <QDockWidget>
#include <QHeaderView>
#include <QImage>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTableView>
#include <QTest>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "runtime/app/board/board_view.h"
#include "runtime/app/gui/alarm_list.h"
#include "runtime/app/gui/main_window.h"
#include "runtime/app/gui/palette.h"
#include "runtime/app/gui/signal_table.h"
#include "runtime/app/gui/window_setup.h"
#include "runtime/project.h"
#include "runtime/session.h"
#include "tests/app/recording_view.h"
#include "tests/board/board_fixture.h"
#include "tests/support/files.h"
#include "tests/support/golden.h"
#include "tests/support/qt_application.h"

namespace fovea::runtime::app::board {
namespace {

namespace fs = std::filesystem;
using namespace board_fixture;

using ::fovea::testing::max_channel_difference;

// Semantic depth of field on the board: the instruments in focus are drawn as they are
// without it, the context ones are blurred.
TEST(Board, ContextBlurBlursTheContextAndLeavesTheFocusSharp) {
    auto session = demo_at(100 * kS);
    auto view = board_for(*session);
    EXPECT_FALSE(view->context_blur()) << "off unless the project's [sdof] board says so";
    const QImage sharp = view->render_still(kSize, 1.0, session->engine().data_time());
    view->set_context_blur(true);
    const QImage blurred = view->render_still(kSize, 1.0, session->engine().data_time());
    const fs::path out = fs::path(FOVEA_BINARY_DIR) / "tests/board_out/board_100s_context_blur.png";
    blurred.save(QString::fromStdString(out.string()));  // for looking at
    const auto& placed = view->frame().instruments;
    std::size_t focus = 0, context = 0;
    for (std::size_t g = 0; g < placed.size(); ++g) {
        const auto& r = placed[g].rect;
        const QRect rect(static_cast<int>(r.x) + 1, static_cast<int>(r.y) + 1,
                         static_cast<int>(r.w) - 2, static_cast<int>(r.h) - 2);
        const std::string name = view->content().groups[g].name;
        if (placed[g].doi >= 0.9f) {
            EXPECT_LE(max_channel_difference(sharp, blurred, rect), 3) << name << " is in focus";
            ++focus;
        } else if (placed[g].doi < 0.3f) {
            EXPECT_GT(max_channel_difference(sharp, blurred, rect), 40) << name << " is context";
            ++context;
        }
    }
    EXPECT_GE(focus, 1u);
    EXPECT_GE(context, 1u);
}

// With the context blurred the window's frames are composited on the blur worker: tick()
// hands them over, the finished image comes back queued, and paintEvent only draws it
// (it composites nothing, and it does not wait while the worker is busy).
class BoardBlurWorker : public ::testing::Test {
  protected:
    void SetUp() override {
        session = demo_at(100 * kS);
        view = board_for(*session);
        view->resize(kSize);
        view->set_context_blur(true);
    }
    // Ticks until the worker's next frame reaches the board.
    bool next_frame() {
        QSignalSpy shown(view.get(), &BoardView::blurred_frame_shown);
        for (int i = 0; i < 200 && shown.isEmpty(); ++i) {
            view->tick(session->engine().data_time());
            shown.wait(20);
        }
        return !shown.isEmpty();
    }
    // What paintEvent draws now.
    QImage painted() {
        QImage image(kSize, QImage::Format_ARGB32_Premultiplied);
        image.fill(Qt::black);
        view->render(&image);
        return image;
    }
    std::unique_ptr<runtime::Session> session;
    std::unique_ptr<BoardView> view;
};

TEST_F(BoardBlurWorker, TheWorkersImageReachesTheWidgetAndPaintOnlyDrawsIt) {
    const std::thread::id gui = std::this_thread::get_id();
    std::atomic<bool> on_gui_thread{false};
    view->set_before_composite([&] { on_gui_thread = std::this_thread::get_id() == gui; });
    ASSERT_TRUE(next_frame());
    QTest::qWait(300);  // no more ticks: a frame still in flight arrives, then all is still
    EXPECT_FALSE(on_gui_thread.load()) << "composited on the worker";
    const QImage frame = view->blurred_frame();
    ASSERT_FALSE(frame.isNull());
    const fs::path out = fs::path(FOVEA_BINARY_DIR) / "tests/board_out/board_100s_blur_worker.png";
    fs::create_directories(out.parent_path());
    frame.save(QString::fromStdString(out.string()));  // for looking at
    const std::uint64_t composited = view->frames_composited();
    ASSERT_GE(composited, 1u);
    QImage shown;
    for (int i = 0; i < 5; ++i) shown = painted();
    EXPECT_EQ(view->frames_composited(), composited) << "paintEvent composited nothing";
    EXPECT_EQ(max_channel_difference(shown, frame, frame.rect()), 0)
        << "it drew the worker's frame";
    // And the frame is the blurred board: context instruments differ from the sharp one.
    view->set_context_blur(false);
    const QImage sharp = painted();
    std::size_t blurred = 0;
    for (const auto& placed : view->frame().instruments) {
        const QRect rect(static_cast<int>(placed.rect.x) + 1, static_cast<int>(placed.rect.y) + 1,
                         static_cast<int>(placed.rect.w) - 2, static_cast<int>(placed.rect.h) - 2);
        if (placed.doi < 0.3f && max_channel_difference(sharp, frame, rect) > 40) ++blurred;
    }
    EXPECT_GE(blurred, 1u);
}

TEST_F(BoardBlurWorker, WhileTheWorkerIsBusyPaintShowsTheLastFinishedFrame) {
    ASSERT_TRUE(next_frame());
    QTest::qWait(300);  // a frame still in flight arrives, then all is still
    const QImage last = view->blurred_frame();
    std::atomic<bool> busy{false}, release{false};
    view->set_before_composite([&] {
        busy = true;
        for (int i = 0; i < 1000 && !release; ++i)  // at most 10 s
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
    });
    view->camera().orbit(30.0f, 0.0f);  // the next frame differs
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!busy && std::chrono::steady_clock::now() < deadline) {
        view->tick(session->engine().data_time());
        QTest::qWait(5);
    }
    ASSERT_TRUE(busy.load());
    const std::uint64_t composited = view->frames_composited();
    const auto start = std::chrono::steady_clock::now();
    const QImage shown = painted();
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5))
        << "paintEvent waited for the worker";
    EXPECT_FALSE(release.load());
    EXPECT_EQ(max_channel_difference(shown, last, last.rect()), 0) << "the last finished frame";
    release = true;
    ASSERT_TRUE(next_frame());
    EXPECT_GT(view->frames_composited(), composited);
    EXPECT_GT(max_channel_difference(view->blurred_frame(), last, last.rect()), 40)
        << "the newer frame replaced it";
}

// The context instruments of `frame` that differ from the sharp board (blurred).
std::size_t blurred_context(const BoardView& view, const QImage& sharp, const QImage& frame) {
    std::size_t blurred = 0;
    for (const auto& placed : view.frame().instruments) {
        const QRect rect(static_cast<int>(placed.rect.x) + 1, static_cast<int>(placed.rect.y) + 1,
                         static_cast<int>(placed.rect.w) - 2, static_cast<int>(placed.rect.h) - 2);
        if (placed.doi < 0.3f && max_channel_difference(sharp, frame, rect) > 40) ++blurred;
    }
    return blurred;
}

// The board's blur takes the display's calibration as the signal overview does (thesis
// 6.5.1): a display on which only a large blur looks unsharp gets a larger step.
TEST(Board, TheDisplaysBlurCalibrationReachesTheBoard) {
    auto session = demo_at(100 * kS);
    auto view = board_for(*session);
    view->set_context_blur(true);
    const std::int64_t t = session->engine().data_time();
    const QImage uncalibrated = view->render_still(kSize, 1.0, t);
    view->set_blur_calibration({.min_visible_blur = 12.0f, .min_blur_difference = 4.0f});
    const QImage calibrated = view->render_still(kSize, 1.0, t);
    std::size_t changed = 0;
    for (const auto& placed : view->frame().instruments) {
        const QRect rect(static_cast<int>(placed.rect.x) + 1, static_cast<int>(placed.rect.y) + 1,
                         static_cast<int>(placed.rect.w) - 2, static_cast<int>(placed.rect.h) - 2);
        const int d = max_channel_difference(uncalibrated, calibrated, rect);
        if (placed.doi >= 0.9f) {
            EXPECT_LE(d, 3) << "in focus: sharp either way";
        }
        if (placed.doi < 0.3f && d > 10) ++changed;
    }
    EXPECT_GE(changed, 1u) << "the context is blurred more on this display";
}

// Auto focus (thesis 6.5: all sharp once the operator is idle) waits while the operator
// works the board, as on the signal overview: keys pressed on the board for longer than
// auto_focus_after keep the context blurred; once they stop, the context turns sharp.
// (Before, the board's blur was never told of any activity and sharpened on schedule.)
TEST(BoardBlurActivity, TheOperatorsInputHoldsTheContextBlurAndIdleSharpensIt) {
    runtime::Project project = demo_project();
    project.sdof.auto_focus_after_ns = 500'000'000;
    project.sdof.transition_ns = 100'000'000;
    auto session = simulated_until(project, 100 * kS);
    auto view = board_for(*session);
    view->resize(kSize);
    const std::int64_t t = session->engine().data_time();
    view->render_still(kSize, 1.0, t);  // laid out until the springs are still
    view->set_context_blur(true);
    // Ticks for `how_long` (pressing a key the board has no use for on every tick when
    // `working`: activity, nothing moves), then the blurred context instruments of the
    // worker's next frame, against the board painted sharp right after it.
    const auto blurred_after = [&](std::chrono::milliseconds how_long, bool working) {
        const auto end = std::chrono::steady_clock::now() + how_long;
        while (std::chrono::steady_clock::now() < end) {
            if (working) {
                QKeyEvent key(QEvent::KeyPress, Qt::Key_Shift, Qt::ShiftModifier);
                QApplication::sendEvent(view.get(), &key);
            }
            view->tick(t);
            QTest::qWait(30);
        }
        QTest::qWait(300);  // the frame in flight arrives
        QSignalSpy shown(view.get(), &BoardView::blurred_frame_shown);
        for (int i = 0; i < 100 && shown.isEmpty(); ++i) {
            view->tick(t);
            shown.wait(20);
        }
        const QImage frame = view->blurred_frame();
        view->set_context_blur(false);
        QImage sharp(kSize, QImage::Format_ARGB32_Premultiplied);
        view->render(&sharp);
        view->set_context_blur(true);
        EXPECT_FALSE(frame.isNull());
        return frame.isNull() ? std::size_t{0} : blurred_context(*view, sharp, frame);
    };
    EXPECT_GE(blurred_after(std::chrono::milliseconds(1500), true), 1u)
        << "still blurred while the operator works";
    EXPECT_EQ(blurred_after(std::chrono::milliseconds(1500), false), 0u) << "all sharp once idle";
}

TEST_F(BoardBlurWorker, DestroyingTheBoardWithAFrameInFlightIsClean) {
    std::atomic<bool> busy{false};
    std::atomic<int> finished{0};
    view->set_before_composite([&] {
        busy = true;
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        ++finished;
    });
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!busy && std::chrono::steady_clock::now() < deadline) {
        view->tick(session->engine().data_time());
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_TRUE(busy.load());
    view->tick(session->engine().data_time());  // and one more waiting behind it
    view.reset();  // waits for the frame in flight, drops the waiting one
    EXPECT_EQ(finished.load(), 1);
    QApplication::processEvents();  // a frame posted on the way out goes nowhere
    QTest::qWait(50);
    EXPECT_EQ(finished.load(), 1) << "the waiting frame was not composited";
}

class BoardAt : public ::testing::TestWithParam<int> {};

TEST_P(BoardAt, ScenarioTimeMatchesItsGoldenAndLaysOutCleanly) {
    const int seconds = GetParam();
    auto session = demo_at(seconds * kS);
    auto view = board_for(*session);
    const QImage image = view->render_still(kSize, 1.0, session->engine().data_time());
    expect_sane_layout(*view);
    expect_matches_golden(image, "board_" + std::to_string(seconds) + "s");
}
INSTANTIATE_TEST_SUITE_P(Demo, BoardAt, ::testing::Values(30, 100, 130));

TEST(Board, AnAlarmRaisesItsGroupsLevelOfDetailWithinTheFirstMinute) {
    auto before = demo_at(40 * kS);
    auto view_before = board_for(*before);
    view_before->render_still(kSize, 1.0, before->engine().data_time());
    const std::size_t tyres = group_index(*view_before, "tyres");
    const int level_before = view_before->frame().instruments[tyres].level;

    auto after = demo_at(60 * kS);
    auto view_after = board_for(*after);
    view_after->render_still(kSize, 1.0, after->engine().data_time());
    const int level_after = view_after->frame().instruments[tyres].level;
    EXPECT_EQ(level_before, 0);
    EXPECT_GE(level_after, 2);  // the multi-bar or more: the low tyre stands out
    EXPECT_GT(view_after->group_doi(tyres), 0.5f);
    EXPECT_LT(view_before->group_doi(tyres), 0.05f);
}

TEST(Board, HoveringAnInstrumentRaisesItsInterestAndDetail) {
    auto session = demo_at(30 * kS);
    auto view = board_for(*session);
    view->render_still(kSize, 1.0, session->engine().data_time());
    const std::size_t electrical = group_index(*view, "electrical");
    const int level_before = view->frame().instruments[electrical].level;
    ASSERT_LT(view->group_doi(electrical), 0.05f);
    const auto centre = view->frame().instruments[electrical].rect.centre();
    const QPointF at(centre.x, centre.y);
    QMouseEvent move(QEvent::MouseMove, at, view->mapToGlobal(at), Qt::NoButton, Qt::NoButton,
                     Qt::NoModifier);
    QApplication::sendEvent(view.get(), &move);
    for (int i = 0; i < 30; ++i) view->tick(session->engine().data_time());
    EXPECT_GT(view->group_doi(electrical), 0.9f);
    EXPECT_GT(view->frame().instruments[electrical].level, level_before);
}

// Issue #20 item 7, the demo at 100 s with the pointer's lens over the centre of the
// board: the groups of unacknowledged alarms (tyres, wheels) keep at least the level
// their alarm DOI calls for (thesis 7.3.3), however much the lens raises the others.
// (Before, the most detail per pixel shrank them to numerics while unalarmed groups grew.)
TEST(Board, TheLensOverTheCentreLeavesTheAlarmedGroupsTheirLevel) {
    auto session = demo_at(100 * kS);
    auto view = board_for(*session);
    const std::int64_t t = session->engine().data_time();
    view->render_still(kSize, 1.0, t);
    const QPointF centre(kSize.width() / 2.0, kSize.height() / 2.0);
    QMouseEvent move(QEvent::MouseMove, centre, view->mapToGlobal(centre), Qt::NoButton,
                     Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(view.get(), &move);
    const QImage image = view->render_still(kSize, 1.0, t);
    const fs::path out = fs::path(FOVEA_BINARY_DIR) / "tests/board_out/board_100s_lens_centre.png";
    fs::create_directories(out.parent_path());
    image.save(QString::fromStdString(out.string()));  // for looking at
    std::size_t lensed = 0;
    for (std::size_t g = 0; g < view->layout_groups().size(); ++g)
        lensed += view->layout_groups()[g].alarm_doi == 0.0f && view->group_doi(g) > 0.5f;
    EXPECT_GE(lensed, 2u) << "the lens raises unalarmed groups";
    for (const char* name : {"tyres", "wheels"}) {
        const std::size_t g = group_index(*view, name);
        const layouts::BoardGroup& group = view->layout_groups()[g];
        ASSERT_GT(group.alarm_doi, 0.5f) << name << " has an unacknowledged alarm";
        const int called_for = layouts::doi_level_cap(
            group.alarm_doi, static_cast<int>(group.level_sizes.size()), -1, 0.0f);
        EXPECT_GE(called_for, 2) << name;
        EXPECT_GE(view->frame().instruments[g].level, called_for) << name;
    }
}

TEST(Board, ClickingAnInstrumentAsksToPinIt) {
    auto session = demo_at(30 * kS);
    auto view = board_for(*session);
    view->render_still(kSize, 1.0, session->engine().data_time());
    const std::size_t wheels = group_index(*view, "wheels");
    QSignalSpy spy(view.get(), &BoardView::pin_requested);
    const auto c = view->frame().instruments[wheels].rect.centre();
    QTest::mouseClick(view.get(), Qt::LeftButton, {},
                      QPoint(static_cast<int>(c.x), static_cast<int>(c.y)));
    ASSERT_EQ(spy.count(), 1);
    EXPECT_EQ(spy.at(0).at(0).value<std::size_t>(), wheels);
    EXPECT_TRUE(spy.at(0).at(1).toBool());
}

TEST(Board, PinnedSignalsKeepTheirGroupInFocus) {
    auto session = demo_at(30 * kS);
    auto view = board_for(*session);
    const std::size_t electrical = group_index(*view, "electrical");
    view->set_pinned_signals({*session->registry().find("battery_voltage")});
    view->render_still(kSize, 1.0, session->engine().data_time());
    EXPECT_TRUE(view->group_pinned(electrical));
    EXPECT_FLOAT_EQ(view->group_doi(electrical), 1.0f);
    EXPECT_EQ(view->frame().instruments[electrical].level,
              static_cast<int>(view->content().groups[electrical].level_sizes.size()) - 1);
}

// The board sends the screen state to the session as a command at every tick: where
// each group is drawn, the pointer and the pins (what the DOI stage takes).
TEST(Board, PostsItsGroupsThePointerAndThePinsToTheSessionAsFocus) {
    auto session = demo_at(30 * kS);
    fovea::testing::RecordingView recording(*session);
    auto view = board_for(recording);
    view->render_still(kSize, 1.0, session->engine().data_time());
    ASSERT_FALSE(recording.focus_posted.empty());
    auto focus = recording.focus_posted.back();
    EXPECT_EQ(focus->viewport_width, static_cast<float>(kSize.width()));
    EXPECT_EQ(focus->viewport_height, static_cast<float>(kSize.height()));
    ASSERT_EQ(focus->groups.size(), view->content().groups.size());
    const auto& placed = view->frame().instruments;
    for (std::size_t g = 0; g < placed.size(); ++g) {
        EXPECT_TRUE(focus->groups[g].visible);
        EXPECT_EQ(focus->groups[g].x, placed[g].rect.x) << view->content().groups[g].name;
        EXPECT_EQ(focus->groups[g].width, placed[g].rect.w) << view->content().groups[g].name;
    }
    EXPECT_FALSE(focus->pointer_inside);
    EXPECT_TRUE(focus->pinned.empty());

    const models::SignalId battery = *session->registry().find("battery_voltage");
    view->set_pinned_signals({battery});
    const QPointF at(200, 150);
    QMouseEvent move(QEvent::MouseMove, at, view->mapToGlobal(at), Qt::NoButton, Qt::NoButton,
                     Qt::NoModifier);
    QApplication::sendEvent(view.get(), &move);
    view->tick(session->engine().data_time());
    focus = recording.focus_posted.back();
    EXPECT_EQ(focus->pinned, std::vector<models::SignalId>{battery});
    EXPECT_TRUE(focus->pointer_inside);
    EXPECT_EQ(focus->pointer_x, 200.0f);
    EXPECT_EQ(focus->pointer_y, 150.0f);
    EXPECT_TRUE(recording.requests.empty()) << "no alarm command from the board";
}

TEST(MainWindow, PinningOnTheBoardPinsInTheSignalBrowserAndBack) {
    auto session = demo_at(30 * kS);
    auto* view = board_for(*session).release();
    gui::MainWindow window(*session, view);
    window.resize(1600, 900);
    view->render_still(kSize, 1.0, session->engine().data_time());
    const std::size_t wheels = group_index(*view, "wheels");
    Q_EMIT view->pin_requested(wheels, true);
    EXPECT_EQ(window.signal_browser().table().pins().size(), 4u);
    EXPECT_TRUE(view->group_pinned(wheels));
    window.signal_browser().table().set_pinned(*session->registry().find("wheel_speed_fl"), false);
    window.signal_browser().table().set_pinned(*session->registry().find("wheel_speed_fr"), false);
    window.signal_browser().table().set_pinned(*session->registry().find("wheel_speed_rl"), false);
    window.signal_browser().table().set_pinned(*session->registry().find("wheel_speed_rr"), false);
    EXPECT_FALSE(view->group_pinned(wheels));
    EXPECT_EQ(window.signal_browser().table().rowCount(), 41);
}

TEST(MainWindow, TheWholeWindowAtOneHundredSeconds) {
    auto session = demo_at(100 * kS);
    application();
    auto window = gui::make_main_window(*session);
    ASSERT_TRUE(window);
    window->resize(1600, 900);
    window->show();
    // Let the board settle and the volume panel's worker deliver its full-size frame.
    for (int i = 0; i < 200; ++i) {
        window->board().tick(session->engine().data_time());
        QApplication::processEvents();
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    const QImage shot = window->grab().toImage();
    const fs::path out = fs::path(FOVEA_BINARY_DIR) / "tests/board_out/window_100s.png";
    fs::create_directories(out.parent_path());
    shot.save(QString::fromStdString(out.string()));
    EXPECT_EQ(window->board().frame().instruments.size(), 7u);
    EXPECT_FALSE(window->findChildren<QDockWidget*>().isEmpty());
    // The signal browser shares the right side with the overview and still shows
    // ten rows or more (four, when Qt shared the height by the overview's size hint).
    const QTableView* signal_rows = window->signal_browser().view();
    EXPECT_GE(
        signal_rows->viewport()->height() / signal_rows->verticalHeader()->defaultSectionSize(),
        10);
    // The coolant alarm is in the list, and its group is shown in more detail than the
    // coarsest level, as are the groups without alarms.
    const QAbstractItemModel* alarms = window->alarm_list().view()->model();
    bool listed = false;
    for (int row = 0; row < alarms->rowCount(); ++row)
        for (int col = 0; col < alarms->columnCount(); ++col)
            listed = listed || alarms->index(row, col).data().toString() == "CoolantOverheat";
    EXPECT_TRUE(listed) << "CoolantOverheat in the alarm list";
    const auto& placed = window->board().frame().instruments;
    EXPECT_GT(placed[group_index(window->board(), "coolant")].level, 0);
    EXPECT_EQ(placed[group_index(window->board(), "electrical")].level, 0);
}

TEST(MainWindow, ControlRoomModeHidesTheMenuAndComesBack) {
    auto session = demo_at(1 * kS);
    auto* view = board_for(*session).release();
    gui::MainWindow window(*session, view);
    window.set_control_room_mode(true);
    EXPECT_TRUE(window.control_room_mode());
    window.set_control_room_mode(false);
    EXPECT_FALSE(window.control_room_mode());
}

// F11 by key, both ways: the menu bar (and its actions) is hidden in the mode, and the
// key that leaves it must still work.
TEST(MainWindow, F11EntersAndLeavesTheControlRoomMode) {
    auto session = demo_at(1 * kS);
    auto* view = board_for(*session).release();
    gui::MainWindow window(*session, view);
    window.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
    QTest::keyClick(&window, Qt::Key_F11);
    EXPECT_TRUE(window.control_room_mode());
    QTest::keyClick(&window, Qt::Key_F11);
    EXPECT_FALSE(window.control_room_mode()) << "F11 leaves the mode with the menu bar hidden";
}

}  // namespace
}  // namespace fovea::runtime::app::board
