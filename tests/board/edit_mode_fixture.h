#pragma once
// The window in edit mode on a commented project a person wrote
// (tests/data/edit/commented.toml) whose simulated car keeps driving meanwhile, and the
// mouse and keys a test drives it with: shared by edit_mode_test.cpp and
// edit_groups_test.cpp.

#include <gtest/gtest.h>
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QContextMenuEvent>
#include <QDockWidget>
#include <QImage>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QMouseEvent>
#include <QPushButton>
#include <QSpinBox>
#include <QStatusBar>
#include <QTableView>
#include <QTableWidget>
#include <QTest>
#include <QTimer>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>
#include "runtime/app/board/board_view.h"
#include "runtime/app/gui/alarm_dialog.h"
#include "runtime/app/gui/group_inspector.h"
#include "runtime/app/gui/main_window.h"
#include "runtime/app/gui/project_editor.h"
#include "runtime/app/gui/signal_table.h"
#include "runtime/project.h"
#include "runtime/project_edit.h"
#include "runtime/session.h"
#include "tests/support/files.h"
#include "tests/support/qt_application.h"

namespace fovea::runtime::app::edit_mode_fixture {

namespace fs = std::filesystem;

class EditMode : public ::testing::Test {
  protected:
    // The commented project in a folder of the test's own, `extra` put under [project];
    // its session running at `speed` times real time.
    void open(const std::string& extra = "", double speed = 1.0) {
        fovea::testing::qt_application("edit_mode_tests");
        std::string text =
            fovea::testing::read_file(fovea::testing::test_data() / "edit/commented.toml");
        text.insert(text.find("[project]\n") + 10, extra);
        std::ofstream(file_, std::ios::binary) << text;
        fs::copy_file(fs::path(FOVEA_SOURCE_DIR) / "models/demo/car.obj", dir_ / "car.obj");
        original_ = text;
        auto project = runtime::load_project(file_);
        ASSERT_TRUE(project) << project.error().str();
        runtime::SessionOptions options;
        options.sim_speed = speed;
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
    // A click (press and release on the spot) on the board.
    void click(QPointF at) {
        for (auto type : {QEvent::MouseButtonPress, QEvent::MouseButtonRelease}) {
            QMouseEvent event(type, at, board_->mapToGlobal(at), Qt::LeftButton,
                              type == QEvent::MouseButtonPress ? Qt::LeftButton : Qt::NoButton,
                              Qt::NoModifier);
            QApplication::sendEvent(board_, &event);
        }
    }
    std::size_t board_group(const std::string& name) const {
        for (std::size_t g = 0; g < board_->content().groups.size(); ++g)
            if (board_->content().groups[g].name == name) return g;
        return board_->content().groups.size();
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

}  // namespace fovea::runtime::app::edit_mode_fixture
