#include "instruments/explore/axes.h"

#include <gtest/gtest.h>

#include "tests/explore/test_table.h"

namespace fovea::instruments::explore {
namespace {

ItemTable table() {
    return testing::make_table({{"P", {2, 4, 6}}, {"N", {-10, 0, 30}}, {"C", {5, 5, 5}}});
}

TEST(Axes, MinMaxSpansEachAxis) {
    const auto maps = axis_maps(table(), std::vector<AxisView>{{0}, {1}}, Mapping::MinMax);
    EXPECT_DOUBLE_EQ(maps[0].height(2), 0.0);
    EXPECT_DOUBLE_EQ(maps[0].height(6), 1.0);
    EXPECT_DOUBLE_EQ(maps[1].height(-10), 0.0);
    EXPECT_DOUBLE_EQ(maps[1].height(30), 1.0);
    EXPECT_DOUBLE_EQ(maps[0].value(0.5), 4.0);
}

TEST(Axes, ConstantColumnSitsInTheMiddle) {
    const auto maps = axis_maps(table(), std::vector<AxisView>{{2}}, Mapping::MinMax);
    EXPECT_DOUBLE_EQ(maps[0].height(5), 0.5);
}

TEST(Axes, ZeroAlignedPutsZeroAtOneHeight) {
    const auto maps = axis_maps(table(), std::vector<AxisView>{{0}, {1}}, Mapping::ZeroAligned);
    // N needs a quarter below zero; P (all positive) takes the same zero height.
    EXPECT_DOUBLE_EQ(maps[0].height(0), 0.25);
    EXPECT_DOUBLE_EQ(maps[1].height(0), 0.25);
    EXPECT_DOUBLE_EQ(maps[0].height(6), 1.0);
    EXPECT_DOUBLE_EQ(maps[1].height(30), 1.0);
    EXPECT_DOUBLE_EQ(maps[1].height(-10), 0.0);
}

TEST(Axes, CommonScaleIsTheSameOnEveryAxis) {
    const auto maps = axis_maps(table(), std::vector<AxisView>{{0}, {1}}, Mapping::Common);
    EXPECT_EQ(maps[0], maps[1]);
    EXPECT_DOUBLE_EQ(maps[0].height(-10), 0.0);
    EXPECT_DOUBLE_EQ(maps[0].height(30), 1.0);
}

TEST(Axes, FlipScaleAndPanActOnHeights) {
    AxisView flipped{.column = 0, .flipped = true};
    AxisView zoomed{.column = 0, .scale = 2.0, .pan = 0.25};
    const auto maps = axis_maps(table(), std::vector<AxisView>{flipped, zoomed}, Mapping::MinMax);
    EXPECT_DOUBLE_EQ(maps[0].height(2), 1.0);
    EXPECT_DOUBLE_EQ(maps[0].height(6), 0.0);
    // Zoom 2 about the middle, then a quarter up: 4 -> 0.75, 5 -> 1.25.
    EXPECT_DOUBLE_EQ(maps[1].height(4), 0.75);
    EXPECT_DOUBLE_EQ(maps[1].height(5), 1.25);
    EXPECT_DOUBLE_EQ(maps[1].value(0.75), 4.0);
}

TEST(Axes, MoveLandsInTheGap) {
    std::vector<AxisView> axes{{0}, {1}, {2}};
    move_axis(axes, 0, 3);  // to the right end
    EXPECT_EQ(axes, (std::vector<AxisView>{{1}, {2}, {0}}));
    move_axis(axes, 2, 1);  // between the first two
    EXPECT_EQ(axes, (std::vector<AxisView>{{1}, {0}, {2}}));
    move_axis(axes, 1, 1);  // its own gap: no change
    EXPECT_EQ(axes, (std::vector<AxisView>{{1}, {0}, {2}}));
}

TEST(Axes, MappingNamesReadBack) {
    for (Mapping m : {Mapping::MinMax, Mapping::ZeroAligned, Mapping::Common})
        EXPECT_EQ(parse_mapping(to_string(m)), m);
    EXPECT_FALSE(parse_mapping("log").has_value());
}

}  // namespace
}  // namespace fovea::instruments::explore
