// The interactive explore panel, offscreen: pictures come from the render thread,
// gestures become brushes and axis changes as explore_view.h says.
#include "instruments/explore/panel/explore_view.h"

#include <gtest/gtest.h>

#include <QApplication>
#include <QContextMenuEvent>
#include <QMenu>
#include <QSignalSpy>
#include <QTest>
#include <QTimer>
#include <cmath>
#include <filesystem>

#include "instruments/explore/brush_eval.h"
#include "tests/explore/test_table.h"
#include "tests/support/qt_application.h"

namespace fovea::instruments::explore {
namespace {

// 2000 items: a ramp, its mirror and a sine, on a 100 ms grid.
std::shared_ptr<const ItemTable> table() {
    std::vector<double> up, down, wave;
    for (int i = 0; i < 2000; ++i) {
        up.push_back(i);
        down.push_back(1999 - i);
        wave.push_back(std::sin(i * 0.01));
    }
    return std::make_shared<const ItemTable>(
        testing::make_table({{"up", up}, {"down", down}, {"wave", wave}}));
}

class ExploreViewTest : public ::testing::Test {
  protected:
    void SetUp() override {
        view.resize(800, 450);
        view.set_table(table());
        view.show();
        ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
        ASSERT_TRUE(QTest::qWaitFor([&] { return view.settled(); }, 5000));
    }
    QPoint on_axis(std::size_t axis, double height) const {
        const PlotGeometry g = view.geometry_now();
        return {static_cast<int>(std::lround(g.axis_x[axis])),
                static_cast<int>(std::lround(g.y_of(height)))};
    }
    QPoint name_of(std::size_t axis) const {
        return {on_axis(axis, 0).x(), view.geometry_now().top - 20};
    }
    void drag(QPoint from, QPoint to, Qt::KeyboardModifiers modifiers = {}) {
        QTest::mousePress(&view, Qt::LeftButton, modifiers, from);
        QTest::mouseMove(&view, (from + to) / 2);
        QTest::mouseMove(&view, to);
        QTest::mouseRelease(&view, Qt::LeftButton, modifiers, to);
    }
    // Opens the context menu at `at` and triggers its action `path` ("Add axis", "wave":
    // an entry of a submenu); false when the menu or the action is not there.
    bool pick_from_menu(QPoint at, QStringList path) {
        bool picked = false;
        QTimer poll;  // the menu runs its own event loop: find it from there
        QObject::connect(&poll, &QTimer::timeout, [&] {
            auto* menu = qobject_cast<QMenu*>(QApplication::activePopupWidget());
            if (!menu) return;
            poll.stop();
            QAction* action = nullptr;
            QMenu* in = menu;
            for (const QString& text : path) {
                action = nullptr;
                for (QAction* a : in ? in->actions() : QList<QAction*>{})
                    if (a->text() == text) action = a;
                if (!action) break;
                in = action->menu();
            }
            if (action && action->isEnabled() && !action->menu()) {
                action->trigger();
                picked = true;
            }
            menu->close();
        });
        poll.start(10);
        QContextMenuEvent event(QContextMenuEvent::Mouse, at, view.mapToGlobal(at));
        QApplication::sendEvent(&view, &event);
        return picked;
    }
    std::vector<std::size_t> columns() const {
        std::vector<std::size_t> c;
        for (const AxisView& a : view.axes()) c.push_back(a.column);
        return c;
    }
    QApplication& app = fovea::testing::qt_application("explore_panel_tests");  // first
    ExploreView view;
};

TEST_F(ExploreViewTest, PreviewWhileChangingThenFullQualityWhenIdle) {
    const auto before = view.frames_shown();
    view.set_mapping(Mapping::Common);
    ASSERT_TRUE(QTest::qWaitFor([&] { return view.frames_shown() > before; }, 5000));
    ASSERT_TRUE(QTest::qWaitFor([&] { return view.settled(); }, 5000));
    EXPECT_GE(view.frames_shown(), before + 1);
    const QImage shot = view.grab().toImage();
    // Lines were drawn: the plot area is not all background.
    int lit = 0;
    for (int y = 60; y < 400; y += 7)
        for (int x = 80; x < 720; x += 7) lit += qGray(shot.pixel(x, y)) > 60;
    EXPECT_GT(lit, 200);
}

TEST_F(ExploreViewTest, ADragAlongAnAxisIsARangeBrushWithItsFocus) {
    QSignalSpy brushes(&view, &ExploreView::brushes_changed);
    drag(on_axis(0, 0.75), on_axis(0, 0.5));
    ASSERT_EQ(view.brushes().size(), 1u);
    EXPECT_EQ(brushes.count(), 1);
    const NamedBrush& b = view.brushes()[0];
    EXPECT_EQ(b.node.kind, BrushNode::Kind::Range);
    EXPECT_EQ(b.node.signal_names[0], "up");
    // The pixel rows the drag started and ended on, as values (1999 over the rows).
    EXPECT_NEAR(b.node.lo, 1000, 10);
    EXPECT_NEAR(b.node.hi, 1500, 10);
    EXPECT_EQ(b.name.rfind("up ", 0), 0u) << b.name;
    EXPECT_EQ(view.current_brush(), 0);
    const auto want = BoundBrush::bind(b.node, *table())->evaluate(*table());
    ASSERT_EQ(view.doi().size(), want.size());
    EXPECT_TRUE(std::equal(want.begin(), want.end(), view.doi().begin()));
    // What the operator sees: the focus in colour, the brush's range on its axis, the
    // line under the pointer with its detail.
    ASSERT_TRUE(QTest::qWaitFor([&] { return view.settled(); }, 5000));
    QTest::mouseMove(&view, on_axis(1, 0.3) - QPoint(60, 0));
    std::filesystem::create_directories(FOVEA_EXPLORE_OUT);
    EXPECT_TRUE(view.grab().save(FOVEA_EXPLORE_OUT "/panel_range_brush.png"));
}

TEST_F(ExploreViewTest, ShiftOrsControlAndsAndTheNamesComeFromTheParts) {
    drag(on_axis(0, 0.9), on_axis(0, 0.6));
    drag(on_axis(2, 0.9), on_axis(2, 0.6), Qt::ShiftModifier);
    ASSERT_EQ(view.brushes().size(), 2u);
    const NamedBrush& either = view.brushes()[1];
    EXPECT_EQ(either.node.kind, BrushNode::Kind::Or);
    EXPECT_EQ(either.node.operands[0], view.brushes()[0].node);
    EXPECT_NE(either.name.find(" or "), std::string::npos) << either.name;
    drag(on_axis(1, 0.5), on_axis(1, 0.0), Qt::ControlModifier);
    ASSERT_EQ(view.brushes().size(), 3u);
    EXPECT_EQ(view.brushes()[2].node.kind, BrushNode::Kind::And);
    view.negate_current_brush();
    ASSERT_EQ(view.brushes().size(), 4u);
    EXPECT_EQ(view.brushes()[3].node.kind, BrushNode::Kind::Not);
    EXPECT_EQ(view.brushes()[3].name.rfind("not ", 0), 0u) << view.brushes()[3].name;
    // And every brush reads back from its text (saved as [[brush]] expr).
    for (const auto& b : view.brushes()) {
        const std::string text = format_brush(b.node);
        EXPECT_EQ(format_brush(parse_brush(text).value()), text);
    }
    view.remove_brush(3);
    EXPECT_EQ(view.current_brush(), -1);
    EXPECT_TRUE(view.doi().empty());
}

TEST_F(ExploreViewTest, ADragAcrossAStripIsAnAngularBrush) {
    // up falls... no: up and down cross; every item's up->down line has the same slope
    // only at the ends, so draw along item 0's line (up = 0 at the bottom, down = 1999 at
    // the top): 45 degrees.
    const PlotGeometry g = view.geometry_now();
    const auto at = [&](double f, double h) {
        return QPoint(static_cast<int>(std::lround(g.axis_x[0] + f * (g.axis_x[1] - g.axis_x[0]))),
                      static_cast<int>(std::lround(g.y_of(h))));
    };
    drag(at(0.2, 0.2), at(0.8, 0.8));
    ASSERT_EQ(view.brushes().size(), 1u);
    const BrushNode& n = view.brushes()[0].node;
    EXPECT_EQ(n.kind, BrushNode::Kind::Angle);
    EXPECT_EQ(n.signal_names, (std::vector<std::string>{"up", "down"}));
    EXPECT_NEAR(n.hi, 45.0, 0.5);
    EXPECT_GT(view.doi()[0], 0.5f);
    EXPECT_EQ(view.doi()[1000], 0.0f);  // the middle item runs flat
}

TEST_F(ExploreViewTest, AxesReorderFlipAndZoomWithTheMouse) {
    drag(name_of(0), name_of(2) + QPoint(40, 0));  // past the last axis
    ASSERT_EQ(view.axes().size(), 3u);
    EXPECT_EQ(view.axes()[0].column, 1u);
    EXPECT_EQ(view.axes()[2].column, 0u);
    QTest::mouseDClick(&view, Qt::LeftButton, {}, name_of(1));
    EXPECT_TRUE(view.axes()[1].flipped);
    QWheelEvent wheel(on_axis(0, 0.5), view.mapToGlobal(on_axis(0, 0.5)), {}, {0, 120},
                      Qt::NoButton, {}, Qt::NoScrollPhase, false);
    QApplication::sendEvent(&view, &wheel);
    EXPECT_NEAR(view.axes()[0].scale, 1.25, 1e-12);
}

TEST_F(ExploreViewTest, AnAxisMenuDuplicatesRemovesAndAddsAxes) {
    ASSERT_TRUE(pick_from_menu(name_of(1), {"Duplicate"}));
    EXPECT_EQ(columns(), (std::vector<std::size_t>{0, 1, 1, 2}));
    ASSERT_TRUE(pick_from_menu(name_of(0), {"Remove"}));
    EXPECT_EQ(columns(), (std::vector<std::size_t>{1, 1, 2}));
    ASSERT_TRUE(pick_from_menu(name_of(2), {"Add axis", "up"}));
    EXPECT_EQ(columns(), (std::vector<std::size_t>{1, 1, 2, 0}));
    ASSERT_TRUE(pick_from_menu(name_of(3), {"Flip"}));
    EXPECT_TRUE(view.axes()[3].flipped);
    EXPECT_TRUE(QTest::qWaitFor([&] { return view.settled(); }, 5000));
    // The last axis cannot go: the menu offers Remove disabled.
    while (view.axes().size() > 1) ASSERT_TRUE(pick_from_menu(name_of(0), {"Remove"}));
    EXPECT_FALSE(pick_from_menu(name_of(0), {"Remove"}));
    EXPECT_EQ(view.axes().size(), 1u);
}

TEST_F(ExploreViewTest, TheReplayCursorsItemIsDrawnOverThePlot) {
    // Item 500 (50 s) runs from up = 500 to down = 1499; three quarters of the way along
    // the strip (past the histogram's bars) it is at height 0.625, where no other item
    // passes (item i is at (1499.25 - 0.5 i) / 1999 there), so that pixel is the cursor's
    // white only with it (the 2 px pen is white on one of the pixels around the line).
    const PlotGeometry g = view.geometry_now();
    const double x = g.axis_x[0] + (g.axis_x[1] - g.axis_x[0]) * 3 / 4;
    const double h = (0.25 * 500 + 0.75 * 1499) / 1999;
    const QPoint at(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(g.y_of(h))));
    auto white = [&] {
        const QImage image = view.grab().toImage();
        for (int dy = -1; dy <= 1; ++dy) {
            const QColor c = image.pixelColor(at + QPoint(0, dy));
            if (c.red() > 240 && c.green() > 240 && c.blue() > 240) return true;
        }
        return false;
    };
    EXPECT_FALSE(white());
    view.set_cursor_time(50'000'000'000);
    EXPECT_TRUE(QTest::qWaitFor(white, 2000));
    view.set_cursor_time(150'000'000'000);  // item 1500 elsewhere
    EXPECT_TRUE(QTest::qWaitFor([&] { return !white(); }, 2000));
}

TEST_F(ExploreViewTest, HoveringALineGivesItsItem) {
    // At the middle of the up->down strip every item passes height 0.5; a point above it
    // lies on the lines of the items whose up is high.
    const PlotGeometry g = view.geometry_now();
    const QPoint at(static_cast<int>(std::lround(g.axis_x[0])) + 4,
                    static_cast<int>(std::lround(g.y_of(0.9))));
    QTest::mouseMove(&view, at);
    ASSERT_TRUE(view.hovered_item());
    EXPECT_NEAR(static_cast<double>(*view.hovered_item()), 0.9 * 1999, 30);
}

}  // namespace
}  // namespace fovea::instruments::explore
