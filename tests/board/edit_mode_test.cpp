// Edit mode in the window (offscreen QTest) on a commented project a person wrote
// (tests/data/edit/commented.toml) whose simulated car keeps driving meanwhile: Ctrl+E,
// an anchor dragged on the board, undo and redo, Ctrl+S saving in place, and a project
// that locks edit mode.

#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QMouseEvent>
#include <QTest>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "runtime/app/board/board_view.h"
#include "runtime/app/gui/main_window.h"
#include "runtime/app/gui/project_editor.h"
#include "runtime/project.h"
#include "runtime/project_edit.h"
#include "runtime/session.h"
#include "tests/support/files.h"
#include "tests/support/qt_application.h"

namespace fovea::runtime::app {
namespace {

namespace fs = std::filesystem;

class EditMode : public ::testing::Test {
  protected:
    // The commented project in a folder of the test's own, `extra` put under [project];
    // its session running in real time.
    void open(const std::string& extra = "") {
        fovea::testing::qt_application("edit_mode_tests");
        std::string text = fovea::testing::read_file(fs::path(std::getenv("FOVEA_TEST_DATA")) /
                                                     "edit/commented.toml");
        text.insert(text.find("[project]\n") + 10, extra);
        std::ofstream(file_, std::ios::binary) << text;
        fs::copy_file(fs::path(FOVEA_SOURCE_DIR) / "models/demo/car.obj", dir_ / "car.obj");
        original_ = text;
        auto project = runtime::load_project(file_);
        ASSERT_TRUE(project) << project.error().str();
        runtime::SessionOptions options;
        options.sim_speed = 1.0;
        auto session = runtime::Session::create(*project, options);
        ASSERT_TRUE(session) << session.error().str();
        session_ = std::move(*session);
        session_->start();
        auto content = board::build_board_content(session_->project(), session_->registry());
        ASSERT_TRUE(content) << content.error().str();
        board_ = new board::BoardView(*session_, std::move(*content));
        window_ = std::make_unique<gui::MainWindow>(*session_, board_);
        window_->resize(1600, 900);
        window_->show();
        ASSERT_TRUE(QTest::qWaitForWindowExposed(window_.get()));
        board_->tick(session_->engine().data_time());
    }
    void TearDown() override {
        window_.reset();
        if (session_) session_->stop();
    }

    glm::vec3 anchor(const runtime::Project& p, const std::string& name) const {
        return *models::scene::find_anchor(p.anchors, name);
    }
    glm::vec3 board_anchor(const std::string& group) const {
        for (const auto& g : board_->content().groups)
            if (g.name == group) return *g.anchor;
        return glm::vec3(0.0f);
    }
    QPointF on_screen(glm::vec3 world) const {
        const auto p = board_->camera().project(
            world, {static_cast<float>(board_->width()), static_cast<float>(board_->height())});
        return {p.pixel.x, p.pixel.y};
    }
    // A left-button drag on the board, moving in steps (the button held throughout).
    void drag(QPointF from, QPointF to) {
        auto send = [&](QEvent::Type type, QPointF at, Qt::MouseButton button,
                        Qt::MouseButtons held) {
            QMouseEvent event(type, at, board_->mapToGlobal(at), button, held, Qt::NoModifier);
            QApplication::sendEvent(board_, &event);
        };
        send(QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
        for (int i = 1; i <= 5; ++i)
            send(QEvent::MouseMove, from + (to - from) * (i / 5.0), Qt::NoButton, Qt::LeftButton);
        send(QEvent::MouseButtonRelease, to, Qt::LeftButton, Qt::NoButton);
    }
    void keys(int key, Qt::KeyboardModifiers modifiers) {
        QTest::keyClick(window_.get(), static_cast<Qt::Key>(key), modifiers);
    }

    fovea::testing::TempDir dir_{"edit_mode"};
    fs::path file_ = dir_ / "commented.toml";
    std::string original_;
    std::unique_ptr<runtime::Session> session_;
    board::BoardView* board_ = nullptr;  // owned by the window
    std::unique_ptr<gui::MainWindow> window_;
};

TEST_F(EditMode, DragAnAnchorUndoRedoAndSaveInPlaceWhileTheDataRuns) {
    open();
    const runtime::Project& opened = session_->project();
    const glm::vec3 before = anchor(opened, "wheel_rl");
    const QPointF grip = on_screen(before);
    const QPointF target = grip + QPointF(80, -30);

    drag(grip, target);  // outside edit mode: turns the view, moves nothing
    EXPECT_EQ(anchor(window_->editor().project(), "wheel_rl"), before);
    EXPECT_EQ(window_->editor().undo_stack().count(), 0);
    board_->reset_camera();

    keys(Qt::Key_E, Qt::ControlModifier);
    ASSERT_TRUE(window_->edit_mode());
    const std::uint64_t appended = session_->engine_stats().appended;
    drag(on_screen(before), target);
    const glm::vec3 moved = anchor(window_->editor().project(), "wheel_rl");
    EXPECT_NE(moved, before);
    const QPointF landed = on_screen(moved);
    EXPECT_NEAR(landed.x(), target.x(), 1.0);
    EXPECT_NEAR(landed.y(), target.y(), 1.0);
    EXPECT_EQ(board_anchor("tyres"), moved) << "the group at the anchor follows it";
    EXPECT_EQ(window_->editor().undo_stack().count(), 1);
    EXPECT_EQ(anchor(session_->project(), "wheel_rl"), before) << "the session is not touched";
    board_->tick(session_->engine().data_time());
    const fs::path shot = fs::path(FOVEA_BINARY_DIR) / "tests/board_out/edit_mode.png";
    fs::create_directories(shot.parent_path());
    board_->grab().save(QString::fromStdString(shot.string()));  // to look at, not compared

    keys(Qt::Key_Z, Qt::ControlModifier);
    EXPECT_EQ(anchor(window_->editor().project(), "wheel_rl"), before);
    EXPECT_EQ(board_anchor("tyres"), before);
    keys(Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    EXPECT_EQ(anchor(window_->editor().project(), "wheel_rl"), moved);
    EXPECT_EQ(board_anchor("tyres"), moved);

    keys(Qt::Key_S, Qt::ControlModifier);
    EXPECT_TRUE(window_->editor().undo_stack().isClean());
    EXPECT_EQ(fovea::testing::read_file(runtime::backup_path(file_)), original_);
    auto saved = runtime::load_project(file_);
    ASSERT_TRUE(saved) << saved.error().str();
    EXPECT_EQ(*saved, window_->editor().project());
    // Only the moved anchor's table was rewritten: the comments are all there.
    const std::string text = fovea::testing::read_file(file_);
    EXPECT_NE(text.find("position = [ 0.0, 0.0, 0.32 ]   # between the wheels"), std::string::npos);
    EXPECT_EQ(text.find("position = [-1.35, 0.78, 0.32]"), std::string::npos);

    // The car drove on through all of it, in the same session.
    for (int i = 0; i < 100 && session_->engine_stats().appended == appended; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_GT(session_->engine_stats().appended, appended);
    EXPECT_EQ(&window_->session(), session_.get());
}

TEST_F(EditMode, EditableFalseLocksEditMode) {
    open("editable = false\n");
    ASSERT_FALSE(session_->project().editable);
    keys(Qt::Key_E, Qt::ControlModifier);
    EXPECT_FALSE(window_->edit_mode());
    window_->set_edit_mode(true);
    EXPECT_FALSE(window_->edit_mode());
    const glm::vec3 before = anchor(session_->project(), "wheel_rl");
    window_->editor().move_anchor("wheel_rl", {before.x, before.y, before.z}, {0, 0, 0});
    EXPECT_EQ(window_->editor().undo_stack().count(), 0);
    EXPECT_EQ(anchor(window_->editor().project(), "wheel_rl"), before);
}

}  // namespace
}  // namespace fovea::runtime::app
