// Levels of detail (thesis 7.2.3, figure 7.5): four redundant wheel-speed sensors as
// LED -> numeric (mean) -> multi-bar -> four bars, areas, goldens of every level, and
// the animated transition between levels.

#include "instruments/lod_tree.h"

#include <gtest/gtest.h>

#include "tests/instruments/fixtures.h"

namespace fovea::instruments::test {
namespace {

GroupSpec wheel_group(std::vector<Level> levels = {}) {
    GroupSpec g;
    g.caption = "Wheel speeds";
    g.sources = {source("FL", "km/h", 0, 160), source("FR", "km/h", 0, 160),
                 source("RL", "km/h", 0, 160), source("RR", "km/h", 0, 160)};
    g.valid = {0, 150, ""};
    g.levels = std::move(levels);
    return g;
}

Inputs wheel_inputs(double rl = 58) {
    Inputs in;
    in.add(82)
        .add(83)
        .add(rl, {}, rl < 70 ? models::AlarmPriority::Medium : models::AlarmPriority::None)
        .add(82.5);
    return in;
}

QImage draw_level(LodTree& tree, std::size_t level, Inputs& in) {
    const QSizeF s = tree.preferred_size(level);
    const FrameInput f = in.frame();
    return render(static_cast<int>(s.width()) + 8, static_cast<int>(s.height()) + 8, 1.0,
                  [&](QPainter& p) { tree.paint(p, QRectF(QPointF(4, 4), s), f, level); });
}

TEST(LodTree, TheDefaultTreeOfFourSensorsIsLedNumericMultiBarBars) {
    LodTree tree(wheel_group());
    ASSERT_EQ(tree.level_count(), 4u);
    EXPECT_EQ(level_name(tree.level(0)), "led");
    EXPECT_EQ(level_name(tree.level(1)), "numeric");
    EXPECT_EQ(level_name(tree.level(2)), "multibar");
    EXPECT_EQ(level_name(tree.level(3)), "bars");
    EXPECT_EQ(tree.instruments(3).size(), 4u);
    EXPECT_EQ(tree.instruments(3)[2].spec().caption, "RL");
}

TEST(LodTree, EachFinerLevelTakesMoreArea) {
    LodTree tree(wheel_group());
    for (std::size_t i = 1; i < tree.level_count(); ++i)
        EXPECT_GT(tree.area(i), 1.5 * tree.area(i - 1)) << i;
    // Four single bars side by side with gaps between them.
    const QSizeF bar = tree.instruments(3)[0].preferred_size();
    EXPECT_DOUBLE_EQ(tree.preferred_size(3).width(), 4 * bar.width() + 3 * 6.0);
    EXPECT_DOUBLE_EQ(tree.preferred_size(3).height(), bar.height());
    // The multi-bar saves most of the space of the single bars (thesis 7.2.3).
    EXPECT_LT(tree.area(2), 0.6 * tree.area(3));
}

TEST(LodTree, EveryLevelMatchesItsGolden) {
    LodTree tree(wheel_group());
    Inputs in = wheel_inputs();
    const char* names[] = {"lod_0_led", "lod_1_numeric", "lod_2_multibar", "lod_3_bars"};
    for (std::size_t level = 0; level < tree.level_count(); ++level)
        EXPECT_GOLDEN(names[level], draw_level(tree, level, in));
}

TEST(LodTree, TheNumericLevelShowsTheMeanAndTheLedTheCollectiveState) {
    LodTree tree(wheel_group());
    Inputs healthy = wheel_inputs(82);
    Inputs deviating = wheel_inputs(58);
    // LED: no colour when all four are fine, the alarm colour when one is not.
    EXPECT_LT(saturated_fraction(draw_level(tree, 0, healthy)), 0.001);
    EXPECT_GT(saturated_fraction(draw_level(tree, 0, deviating)), 0.03);
    // The numeric mean of 82, 83, 82 and 82.5 reads 82.4; drawing the mean by hand gives the same
    // picture.
    GroupSpec mean_only = wheel_group({{Kind::Numeric, false, {}}});
    mean_only.sources = {source("mean", "km/h", 0, 160)};
    LodTree single(mean_only);
    Inputs mean;
    mean.add(82.375);
    EXPECT_LT(differing_fraction(draw_level(tree, 1, healthy), draw_level(single, 0, mean)), 0.001);
}

TEST(LodTree, PerSourceLevelsPassEachInstrumentItsOwnSource) {
    LodTree tree(wheel_group({{Kind::Gauge, true, {}}}));
    Inputs in = wheel_inputs();
    EXPECT_GOLDEN("lod_gauges_per_source", draw_level(tree, 0, in));
    ASSERT_EQ(tree.instruments(0).size(), 4u);
    EXPECT_FALSE(tree.needs_repaint(in.frame(), 0));
    in.sources[3].value = 120;  // only the fourth gauge changes
    EXPECT_TRUE(tree.needs_repaint(in.frame(), 0));
    EXPECT_TRUE(tree.instruments(0)[3].needs_repaint(
        FrameInput{in.now, std::span(in.sources).subspan(3, 1)}));
    EXPECT_FALSE(tree.instruments(0)[0].needs_repaint(
        FrameInput{in.now, std::span(in.sources).subspan(0, 1)}));
}

TEST(LodTree, ATransitionCrossFadesFromOneLevelToTheNext) {
    LodTree tree(wheel_group());
    Inputs in = wheel_inputs();
    const QSizeF from = tree.preferred_size(1), to = tree.preferred_size(2);
    EXPECT_EQ(LodTree::transition_size(from, to, 0.0), from);
    EXPECT_EQ(LodTree::transition_size(from, to, 1.0), to);
    const QSizeF half = LodTree::transition_size(from, to, 0.5);
    EXPECT_DOUBLE_EQ(half.width(), (from.width() + to.width()) / 2);  // smoothstep(0.5) = 0.5
    auto frame_at = [&](double t) {
        const QSizeF s = LodTree::transition_size(from, to, t);
        const FrameInput f = in.frame();
        return render(
            static_cast<int>(to.width()) + 8, static_cast<int>(to.height()) + 8, 1.0,
            [&](QPainter& p) { tree.paint_transition(p, QRectF(QPointF(4, 4), s), f, 1, 2, t); });
    };
    const QImage mid = frame_at(0.5);
    EXPECT_GOLDEN("lod_transition_numeric_to_multibar_half", mid);
    // The ends of the transition are the levels themselves.
    const QImage end = frame_at(1.0);
    EXPECT_LT(differing_fraction(end, draw_level(tree, 2, in)), 0.001);
    EXPECT_GT(differing_fraction(mid, end), 0.05);
}

}  // namespace
}  // namespace fovea::instruments::test
