#pragma once
// What the board's tests share (board_test.cpp, backdrop_test.cpp): the offscreen
// application with the window's palette and font, the demo project, a project's simulated
// bus run to a data time, a board on a session, and the checks of a picture and a layout.

#include <gtest/gtest.h>

#include <QApplication>
#include <QFont>
#include <QImage>
#include <chrono>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>

#include "layouts/rect.h"
#include "runtime/app/board/board_view.h"
#include "runtime/app/gui/palette.h"
#include "runtime/project.h"
#include "runtime/session.h"
#include "tests/support/golden.h"
#include "tests/support/qt_application.h"

namespace fovea::runtime::app::board::board_fixture {

inline constexpr std::int64_t kS = 1'000'000'000;
inline const QSize kSize(1280, 720);

inline QApplication& application() {
    static QApplication* app = [] {
        QApplication* a = &fovea::testing::qt_application("board_tests");
        a->setPalette(gui::control_room_palette());
        a->setFont(QFont("DejaVu Sans", 10));
        return a;
    }();
    return *app;
}

inline const runtime::Project& demo_project() {
    static const runtime::Project project = [] {
        auto p = runtime::load_project(std::filesystem::path(FOVEA_SOURCE_DIR) /
                                       "models/demo/demo.toml");
        if (!p) throw std::runtime_error(p.error().str());
        return std::move(*p);
    }();
    return project;
}

// `project`'s simulated bus at full speed until data time `at`; everything processed.
inline std::unique_ptr<runtime::Session> simulated_until(const runtime::Project& project,
                                                         std::int64_t at) {
    runtime::SessionOptions options;
    options.sim_speed = 0.0;
    options.sim_duration_ns = at;
    auto session = runtime::Session::create(project, options);
    if (!session) throw std::runtime_error(session.error().str());
    (*session)->start();
    while (!(*session)->finished()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    (*session)->stop();
    return std::move(*session);
}

// The demo vehicle at full speed until data time `at`.
inline std::unique_ptr<runtime::Session> demo_at(std::int64_t at) {
    return simulated_until(demo_project(), at);
}

inline std::unique_ptr<BoardView> board_for(runtime::SessionView& s) {
    application();
    auto content = build_board_content(s.project(), s.registry());
    if (!content) throw std::runtime_error(content.error().str());
    return std::make_unique<BoardView>(s, std::move(*content));
}

inline std::size_t group_index(const BoardView& view, std::string_view name) {
    const auto& groups = view.content().groups;
    for (std::size_t g = 0; g < groups.size(); ++g)
        if (groups[g].name == name) return g;
    ADD_FAILURE() << "no group " << name;
    return 0;
}

// tests/board/golden/NAME.png, by the policy of tests/support/golden_policy.h; every
// picture is also written to <build>/tests/board_out/ for looking at.
inline void expect_matches_golden(const QImage& image, const std::string& name) {
    EXPECT_GOLDEN_IMAGE(
        image,
        {.golden = std::filesystem::path(FOVEA_SOURCE_DIR) / "tests/board/golden" / (name + ".png"),
         .shown = std::filesystem::path(FOVEA_BINARY_DIR) / "tests/board_out" / (name + ".png")});
}

inline void expect_sane_layout(const BoardView& view) {
    const auto& placed = view.frame().instruments;
    const layouts::Rect screen{0, 0, static_cast<float>(kSize.width()),
                               static_cast<float>(kSize.height())};
    for (std::size_t i = 0; i < placed.size(); ++i) {
        EXPECT_TRUE(placed[i].rect.inside(screen, 0.5f)) << view.content().groups[i].name;
        for (std::size_t j = i + 1; j < placed.size(); ++j)
            EXPECT_EQ(layouts::overlap_area(placed[i].rect, placed[j].rect), 0.0f)
                << view.content().groups[i].name << " overlaps " << view.content().groups[j].name;
    }
}

}  // namespace fovea::runtime::app::board::board_fixture
