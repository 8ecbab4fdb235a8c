#include "layouts/anchoring.h"
#include "layouts/focus.h"

#include <gtest/gtest.h>

namespace fovea::layouts {
namespace {

using models::scene::ScreenPoint;

ScreenPoint visible(glm::vec2 p) {
    ScreenPoint s;
    s.pixel = p;
    s.in_front = s.on_screen = true;
    s.depth = 5.0f;
    return s;
}

TEST(LeaderLine, RunsFromTheDotToTheBorderTowardsTheCentre) {
    const Rect r{100, 100, 80, 40};  // centre (140, 120)
    const LeaderLine side = leader_line(r, visible({300, 120}));
    EXPECT_TRUE(side.drawn);
    EXPECT_EQ(side.from, glm::vec2(300, 120));
    EXPECT_EQ(side.to, glm::vec2(180, 120));
    // Diagonally below: the line leaves through the bottom edge first.
    const LeaderLine below = leader_line(r, visible({240, 220}));
    EXPECT_TRUE(below.drawn);
    EXPECT_NEAR(below.to.x, 160.0f, 1e-4f);
    EXPECT_NEAR(below.to.y, 140.0f, 1e-4f);
}

TEST(LeaderLine, NoLineWhenTheInstrumentSitsOnItsAnchorOrTheAnchorIsHidden) {
    const Rect r{100, 100, 80, 40};
    EXPECT_FALSE(leader_line(r, visible({120, 110})).drawn);
    ScreenPoint behind = visible({400, 400});
    behind.in_front = behind.on_screen = false;
    EXPECT_FALSE(leader_line(r, behind).drawn);
}

TEST(Anchoring, ProjectsEveryAnchorLikeTheCamera) {
    models::scene::OrbitCamera camera;
    const std::vector<glm::vec3> anchors{{1.35f, 0.78f, 0.32f}, {-1.35f, -0.78f, 0.32f}, {0, 0, 0}};
    std::vector<ScreenPoint> out;
    project_anchors(camera, anchors, {800, 600}, out);
    ASSERT_EQ(out.size(), 3u);
    for (std::size_t i = 0; i < anchors.size(); ++i) EXPECT_EQ(out[i].pixel, camera.project(anchors[i], {800, 600}).pixel);
}

TEST(MagicLens, FullInterestUnderThePointerNoneFarAway) {
    const glm::vec2 screen(1000, 600);
    const MagicLens lens = magic_lens({500, 300}, screen);
    EXPECT_FLOAT_EQ(lens.inner_radius, 0.12f * 600);
    EXPECT_FLOAT_EQ(lens.outer_radius, 0.32f * 600);
    EXPECT_FLOAT_EQ(interest(lens, glm::vec2(500, 300)), 1.0f);
    EXPECT_FLOAT_EQ(interest(lens, glm::vec2(560, 300)), 1.0f);
    EXPECT_FLOAT_EQ(interest(lens, glm::vec2(900, 300)), 0.0f);
    // Falls monotonically in between.
    float last = 1.0f;
    for (float x = 572; x <= 692; x += 10) {
        const float v = interest(lens, glm::vec2(x, 300));
        EXPECT_LE(v, last);
        EXPECT_GE(v, 0.0f);
        last = v;
    }
    EXPECT_GT(interest(lens, glm::vec2(620, 300)), 0.0f);
    EXPECT_LT(interest(lens, glm::vec2(620, 300)), 1.0f);
}

TEST(MagicLens, AnInstrumentCountsAtItsNearestPoint) {
    const MagicLens lens = magic_lens({500, 300}, {1000, 600});
    EXPECT_FLOAT_EQ(interest(lens, Rect{450, 250, 200, 100}), 1.0f);  // under the pointer
    const Rect far{800, 280, 60, 40};                                  // 300 px to the right
    EXPECT_FLOAT_EQ(interest(lens, far), interest(lens, glm::vec2(800, 300)));
    EXPECT_LT(interest(lens, far), interest(lens, Rect{600, 280, 60, 40}));
}

TEST(FocusRegion, CentreAndGoldenCut) {
    const glm::vec2 screen(1618, 1000);
    EXPECT_EQ(focus_region(FocusPlace::Centre, screen).centre, glm::vec2(809, 500));
    const FocusRegion golden = focus_region(FocusPlace::GoldenCut, screen);
    EXPECT_NEAR(golden.centre.x, 1000.0f, 0.1f);
    EXPECT_NEAR(golden.centre.y, 1000.0f - 1000.0f / 1.6180339887f, 0.1f);
    EXPECT_FLOAT_EQ(interest(golden, golden.centre), 1.0f);
}

TEST(FocusRegion, EllipseFollowsTheScreensShape) {
    const FocusRegion r = focus_region(FocusPlace::Centre, {2000, 1000});  // radii 300 x 150
    EXPECT_FLOAT_EQ(interest(r, glm::vec2(1000 + 290, 500)), 1.0f);
    EXPECT_FLOAT_EQ(interest(r, glm::vec2(1000, 500 + 145)), 1.0f);
    EXPECT_LT(interest(r, glm::vec2(1000, 500 + 290)), 1.0f);  // the same distance is outside vertically
    EXPECT_FLOAT_EQ(interest(r, glm::vec2(1000 + 300 * 2.6f, 500)), 0.0f);
    EXPECT_FLOAT_EQ(interest(r, Rect{0, 0, 2000, 1000}), 1.0f);
}

}  // namespace
}  // namespace fovea::layouts
