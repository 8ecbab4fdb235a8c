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
    for (std::size_t i = 0; i < anchors.size(); ++i)
        EXPECT_EQ(out[i].pixel, camera.project(anchors[i], {800, 600}).pixel);
}

TEST(FocusArea, FullInterestInsideTheInnerRadiusNoneBeyondTheOuter) {
    const FocusArea lens{{500, 300}, 72, 192};
    EXPECT_FLOAT_EQ(interest(lens, glm::vec2(500, 300)), 1.0f);
    EXPECT_FLOAT_EQ(interest(lens, glm::vec2(560, 300)), 1.0f);
    EXPECT_FLOAT_EQ(interest(lens, glm::vec2(500 + 132, 300)), 0.5f);  // halfway: smoothstep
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
    // A region with no inner radius: full interest at its centre only.
    const FocusArea region{{0, 0}, 0, 100};
    EXPECT_FLOAT_EQ(interest(region, glm::vec2(0, 0)), 1.0f);
    EXPECT_LT(interest(region, glm::vec2(1, 0)), 1.0f);
}

TEST(FocusArea, AnInstrumentCountsAtItsNearestPoint) {
    const FocusArea lens{{500, 300}, 72, 192};
    EXPECT_FLOAT_EQ(interest(lens, Rect{450, 250, 200, 100}), 1.0f);  // under the pointer
    const Rect far{800, 280, 60, 40};                                 // 300 px to the right
    EXPECT_FLOAT_EQ(interest(lens, far), interest(lens, glm::vec2(800, 300)));
    EXPECT_LT(interest(lens, far), interest(lens, Rect{600, 280, 60, 40}));
    EXPECT_FLOAT_EQ(interest(lens, Rect{640, 260, 50, 20}), interest(lens, glm::vec2(640, 280)));
}

TEST(FocusPlace, CentreAndGoldenCut) {
    const glm::vec2 screen(1618, 1000);
    EXPECT_EQ(focus_point(FocusPlace::Centre, screen), glm::vec2(809, 500));
    const glm::vec2 golden = focus_point(FocusPlace::GoldenCut, screen);
    EXPECT_NEAR(golden.x, 1618.0f - 1618.0f / 1.6180339887f, 0.1f);
    EXPECT_NEAR(golden.y, 1000.0f - 1000.0f / 1.6180339887f, 0.1f);
}

}  // namespace
}  // namespace fovea::layouts
