#include "instruments/explore/hit_test.h"

#include <gtest/gtest.h>

#include <cmath>

#include "instruments/explore/brush_eval.h"
#include "tests/explore/test_table.h"

namespace fovea::instruments::explore {
namespace {

using testing::make_table;

// Three axes at x = 56, 400, 744 (800 wide), rows 44 .. 420.
PlotGeometry geometry() {
    return plot_geometry(800, 450, 3, {});
}

TEST(ExploreHitTest, NamesAxesStripsAndNothing) {
    const PlotGeometry g = geometry();
    ASSERT_EQ(g.axis_x.size(), 3u);
    EXPECT_EQ(hit_test(g, 402, 20).part, PlotHit::Part::AxisName);
    EXPECT_EQ(hit_test(g, 402, 20).axis, 1u);
    const PlotHit on_axis = hit_test(g, 742, g.y_of(0.25));
    EXPECT_EQ(on_axis.part, PlotHit::Part::Axis);
    EXPECT_EQ(on_axis.axis, 2u);
    EXPECT_NEAR(on_axis.height, 0.25, 1e-9);
    const PlotHit strip = hit_test(g, 56 + 0.75 * 344, g.y_of(0.5));
    EXPECT_EQ(strip.part, PlotHit::Part::Strip);
    EXPECT_EQ(strip.axis, 0u);
    EXPECT_NEAR(strip.fraction, 0.75, 1e-9);
    EXPECT_EQ(hit_test(g, 400, 440).part, PlotHit::Part::None);  // below the plot
    EXPECT_EQ(hit_test(g, 10, 200).part, PlotHit::Part::None);   // left of the first axis
}

TEST(ExploreHitTest, DropGapsAreBetweenAxes) {
    const PlotGeometry g = geometry();
    EXPECT_EQ(drop_gap(g, 10), 0u);
    EXPECT_EQ(drop_gap(g, 300), 1u);
    EXPECT_EQ(drop_gap(g, 500), 2u);
    EXPECT_EQ(drop_gap(g, 790), 3u);
}

TEST(ExploreHitTest, ARangeDragGivesTheValuesOfItsEndsInOrder) {
    const ItemTable t = make_table({{"a", {0, 10, 20}}, {"b", {5, 6, 7}}});
    const std::vector<AxisView> axes{{0}, {1, true}};  // b flipped
    const auto maps = axis_maps(t, axes, Mapping::MinMax);
    const auto a = drawn_range(t, axes, maps, 0, 0.8, 0.3);
    ASSERT_TRUE(a);
    EXPECT_EQ(a->signal_names[0], "a");
    EXPECT_NEAR(a->lo, 6.0, 1e-9);  // a runs 0 .. 20
    EXPECT_NEAR(a->hi, 16.0, 1e-9);
    EXPECT_EQ(a->falloff, 0.0);
    const auto b = drawn_range(t, axes, maps, 1, 0.0, 0.25, 0.5);  // flipped: 7 at the bottom
    ASSERT_TRUE(b);
    EXPECT_NEAR(b->lo, 6.5, 1e-9);
    EXPECT_NEAR(b->hi, 7.0, 1e-9);
    EXPECT_NEAR(b->falloff, 0.25, 1e-9);
}

// A line drawn along an item's own segment selects it, and the angle is that of the
// brush's normalisation whatever the axes' flips.
TEST(ExploreHitTest, AnAngleDragSelectsTheItemsAlongTheDrawnLine) {
    const ItemTable t = make_table({{"a", {0, 10, 0, 10}}, {"b", {0, 10, 10, 0}}});
    for (const bool flip : {false, true}) {
        const std::vector<AxisView> axes{{0}, {1, flip}};
        const auto maps = axis_maps(t, axes, Mapping::MinMax);
        // Item 2 runs from a = 0 to b = 10: an angle of atan(1) = 45 degrees.
        const double ha = maps[0].height(0.0), hb = maps[1].height(10.0);
        const auto brush =
            drawn_angle(t, axes, maps, 0, 0.2, ha + 0.2 * (hb - ha), 0.7, ha + 0.7 * (hb - ha));
        ASSERT_TRUE(brush) << flip;
        EXPECT_EQ(brush->kind, BrushNode::Kind::Angle);
        EXPECT_NEAR(brush->hi, 45.0, 1e-9);
        EXPECT_NEAR(brush->lo, 40.0, 1e-9);
        const auto doi = BoundBrush::bind(*brush, t)->evaluate(t);
        EXPECT_EQ(doi, (std::vector<float>{0, 0, 1, 0})) << flip;
    }
    const auto maps = axis_maps(t, std::vector<AxisView>{{0}, {1}}, Mapping::MinMax);
    EXPECT_FALSE(drawn_angle(t, std::vector<AxisView>{{0}, {1}}, maps, 0, 0.5, 0.1, 0.5, 0.9));
}

TEST(ExploreHitTest, TheNearestLineWithinTheToleranceIsFound) {
    const ItemTable t = make_table({{"a", {0, 10, 5}}, {"b", {10, 0, 5}}});
    const std::vector<AxisView> axes{{0}, {1}};
    const auto maps = axis_maps(t, axes, Mapping::MinMax);
    // At a quarter of the strip: item 0 at 0.25, item 1 at 0.75, item 2 at 0.5.
    EXPECT_EQ(nearest_item(t, axes, maps, 0, 0.25, 0.26, 0.02), 0u);
    EXPECT_EQ(nearest_item(t, axes, maps, 0, 0.25, 0.74, 0.02), 1u);
    EXPECT_EQ(nearest_item(t, axes, maps, 0, 0.25, 0.52, 0.05), 2u);
    EXPECT_FALSE(nearest_item(t, axes, maps, 0, 0.25, 0.40, 0.05));
}

}  // namespace
}  // namespace fovea::instruments::explore
