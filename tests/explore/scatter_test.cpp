// The linked scatterplot: points where their values map, focus in colour over grey
// context, overplotting as density, and a dragged rectangle as and(range, range).
#include "instruments/explore/scatter.h"

#include <gtest/gtest.h>

#include <QTest>

#include "instruments/explore/brush_eval.h"
#include "instruments/explore/panel/scatter_view.h"
#include "tests/explore/test_table.h"
#include "tests/support/qt_application.h"

namespace fovea::instruments::explore {
namespace {

using testing::make_table;

Rgb pixel(const Image& image, int x, int y) {
    const std::uint8_t* p = image.at(x, y);
    return {p[0], p[1], p[2]};
}

TEST(ExploreScatter, PointsLieWhereTheirValuesMapFocusInColour) {
    const ItemTable t = make_table({{"a", {0, 10, 5, 5}}, {"b", {0, 10, 2, 2}}});
    const std::vector<float> doi{0, 0, 1, 0};
    ScatterRequest r{.table = &t, .doi = doi, .x = {0}, .y = {1}, .width = 200, .height = 200};
    Image image;
    render_scatter(r, image);
    const ScatterFrame f = scatter_frame(r);
    EXPECT_DOUBLE_EQ(f.px(0), 28.0);
    EXPECT_DOUBLE_EQ(f.py(10), 28.0);
    const PlotStyle style;
    EXPECT_EQ(pixel(image, 100, 100), style.background);
    const Rgb low = pixel(image, f.column(0), f.row(0));  // the bottom row's point
    EXPECT_NE(low, style.background);
    EXPECT_NEAR(low.r, low.g, 4);  // context is grey (over the blue-grey background)
    EXPECT_LT(low.b - low.r, 16);
    // Items 2 and 3 share a pixel: half focus, half context, the focus blue showing.
    const Rgb shared = pixel(image, f.column(5), f.row(2));
    EXPECT_GT(shared.b, shared.r + 40);
    // Twice the context in one pixel is denser (lighter) than once.
    const ItemTable twice = make_table({{"a", {0, 0, 10}}, {"b", {0, 0, 10}}});
    ScatterRequest r2{.table = &twice, .x = {0}, .y = {1}, .width = 200, .height = 200};
    Image image2;
    render_scatter(r2, image2);
    const ScatterFrame f2 = scatter_frame(r2);
    EXPECT_GT(pixel(image2, f2.column(0), f2.row(0)).r, pixel(image2, f2.column(10), f2.row(10)).r);
}

TEST(ExploreScatter, ADraggedRectangleIsABrushOnBothColumns) {
    fovea::testing::qt_application("explore_panel_tests");
    auto t = std::make_shared<const ItemTable>(
        make_table({{"a", {0, 2, 4, 6, 8, 10}}, {"b", {0, 10, 4, 6, 2, 8}}}));
    ScatterView view;
    view.resize(240, 240);
    view.set_table(t);
    view.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
    struct Drawn {
        BrushNode brush;
        std::string name;
        Qt::KeyboardModifiers modifiers;
    };
    std::vector<Drawn> drawn;
    QObject::connect(&view, &ScatterView::brush_drawn,
                     [&](const BrushNode& b, const std::string& n, Qt::KeyboardModifiers m) {
                         drawn.push_back({b, n, m});
                     });
    const ScatterFrame f = view.frame();
    // Around (4, 4) and (6, 6): items 2 and 3.
    const QPoint from(static_cast<int>(f.px(3)), static_cast<int>(f.py(7)));
    const QPoint to(static_cast<int>(f.px(7)), static_cast<int>(f.py(3)));
    QTest::mousePress(&view, Qt::LeftButton, {}, from);
    QTest::mouseMove(&view, to);
    QTest::mouseRelease(&view, Qt::LeftButton, Qt::ShiftModifier, to);
    ASSERT_EQ(drawn.size(), 1u);
    EXPECT_EQ(drawn[0].brush.kind, BrushNode::Kind::And);
    EXPECT_EQ(drawn[0].modifiers, Qt::ShiftModifier);
    EXPECT_EQ(BoundBrush::bind(drawn[0].brush, *t)->evaluate(*t),
              (std::vector<float>{0, 0, 1, 1, 0, 0}));
    EXPECT_NE(drawn[0].name.find(" and "), std::string::npos) << drawn[0].name;
}

}  // namespace
}  // namespace fovea::instruments::explore
