// `fovea explore --window` offscreen: the project's brushes listed and current, a brush
// drawn in the panel joins the list, the focused intervals reach the status bar and the
// jump keys, and File > Save brushes rewrites only the [[brush]] tables in place.
#include "runtime/app/gui/explore_window.h"

#include <gtest/gtest.h>

#include <QListWidget>
#include <QTest>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "instruments/explore/panel/explore_view.h"
#include "instruments/explore/panel/scatter_view.h"
#include "tests/explore/test_table.h"
#include "tests/support/qt_application.h"

namespace fovea::runtime::app::gui {
namespace {

namespace fs = std::filesystem;
namespace explore = instruments::explore;

constexpr const char* kProject = R"toml(# Kept byte for byte: only [[brush]] tables change.
[project]
name = "explore window"

[[signal]]
name = "up"  # a ramp

[[signal]]
name = "wave"

# The first brush.
[[brush]]
name = "high"
expr = "range(up, 1500, 2000)"
)toml";

std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

class ExploreWindowTest : public ::testing::Test {
  protected:
    void SetUp() override {
        dir = fs::temp_directory_path() / ("fovea_explore_window_" + std::to_string(::getpid()));
        fs::create_directories(dir);
        std::ofstream(dir / "p.toml") << kProject;
        auto loaded = runtime::load_project(dir / "p.toml");
        ASSERT_TRUE(loaded) << loaded.error().str();
        project = std::move(*loaded);
        std::vector<double> up, wave;
        for (int i = 0; i < 2000; ++i) {
            up.push_back(i);
            wave.push_back(std::sin(i * 0.05));
        }
        items = std::make_shared<const explore::ItemTable>(
            explore::testing::make_table({{"up", up}, {"wave", wave}}));
    }
    void TearDown() override { fs::remove_all(dir); }

    QApplication& app = fovea::testing::qt_application("explore_window_tests");
    fs::path dir;
    runtime::Project project;
    std::shared_ptr<const explore::ItemTable> items;
};

TEST_F(ExploreWindowTest, ListsDrawsJumpsAndSavesBrushes) {
    ExploreWindow window(project, items);
    window.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
    ASSERT_EQ(window.brush_list().count(), 1);
    EXPECT_EQ(window.brush_list().currentRow(), 0);
    // Items 1500 .. 1999 on a 100 ms grid: one interval of 50 s.
    EXPECT_NE(window.status_text().toStdString().find("'high': 1 focused intervals, 50.0 s"),
              std::string::npos)
        << window.status_text().toStdString();
    QTest::keyClick(&window, Qt::Key_Right, Qt::ControlModifier | Qt::ShiftModifier);
    EXPECT_NE(window.status_text().toStdString().find("cursor at 150.000 s"), std::string::npos)
        << window.status_text().toStdString();

    // A range brush drawn on the wave axis (the panel's own tests cover the gestures).
    explore::ExploreView& view = window.view();
    const auto g = view.geometry_now();
    const QPoint from(static_cast<int>(std::lround(g.axis_x[1])),
                      static_cast<int>(std::lround(g.y_of(0.95))));
    const QPoint to(from.x(), static_cast<int>(std::lround(g.y_of(0.6))));
    QTest::mousePress(&view, Qt::LeftButton, {}, from);
    QTest::mouseMove(&view, to);
    QTest::mouseRelease(&view, Qt::LeftButton, {}, to);
    ASSERT_EQ(window.brush_list().count(), 2);
    EXPECT_EQ(window.brush_list().currentRow(), 1);
    window.brush_list().setCurrentRow(0);
    EXPECT_EQ(view.current_brush(), 0);

    // A rectangle on the linked scatterplot (up against wave) becomes the current brush.
    explore::ScatterView& scatter = window.scatter();
    const auto f = scatter.frame();
    QTest::mousePress(&scatter, Qt::LeftButton, {},
                      QPoint(static_cast<int>(f.px(100)), static_cast<int>(f.py(0.9))));
    QTest::mouseMove(&scatter, QPoint(static_cast<int>(f.px(900)), static_cast<int>(f.py(0.2))));
    QTest::mouseRelease(&scatter, Qt::LeftButton, {},
                        QPoint(static_cast<int>(f.px(900)), static_cast<int>(f.py(0.2))));
    ASSERT_EQ(window.brush_list().count(), 3);
    EXPECT_EQ(view.current_brush(), 2);
    EXPECT_EQ(view.brushes()[2].node.kind, explore::BrushNode::Kind::And);
    EXPECT_FALSE(view.doi().empty());
    ASSERT_TRUE(QTest::qWaitFor([&] { return view.settled(); }, 5000));
    fs::create_directories(FOVEA_EXPLORE_OUT);
    EXPECT_TRUE(window.grab().save(FOVEA_EXPLORE_OUT "/explore_window.png"));

    ASSERT_TRUE(window.save_brushes()) << window.status_text().toStdString();
    const std::string saved = read_text(dir / "p.toml");
    EXPECT_EQ(saved.rfind(kProject, 0), 0u) << saved;  // everything before kept as it was
    EXPECT_NE(saved.find("name = \"" + view.brushes()[1].name + "\""), std::string::npos);
    auto again = runtime::load_project(dir / "p.toml");
    ASSERT_TRUE(again) << again.error().str();
    ASSERT_EQ(again->brushes.size(), 3u);
    EXPECT_EQ(again->brushes[1].expr, explore::format_brush(view.brushes()[1].node));
    EXPECT_TRUE(fs::exists(dir / "p.toml.bak"));
}

}  // namespace
}  // namespace fovea::runtime::app::gui
