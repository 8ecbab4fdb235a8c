#include "models/scene/camera.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

namespace fovea::models::scene {
namespace {

constexpr glm::vec2 kScreen(1000.0f, 600.0f);

OrbitCamera front_view() {
    OrbitCamera c;
    c.azimuth_deg = 0.0f;  // eye on +x, looking back along -x at the car's nose
    c.elevation_deg = 0.0f;
    c.distance = 10.0f;
    return c;
}

TEST(OrbitCamera, TargetProjectsToTheScreenCentre) {
    for (Projection p : {Projection::Perspective, Projection::Orthographic}) {
        OrbitCamera c = front_view();
        c.projection = p;
        c.target = {1.0f, 2.0f, 0.5f};
        c.orbit(33.0f, 21.0f);
        const ScreenPoint s = c.project(c.target, kScreen);
        EXPECT_NEAR(s.pixel.x, 500.0f, 1e-3f);
        EXPECT_NEAR(s.pixel.y, 300.0f, 1e-3f);
        EXPECT_NEAR(s.depth, c.distance, 1e-4f);
        EXPECT_TRUE(s.on_screen);
    }
}

TEST(OrbitCamera, AxesLandWhereAViewerExpects) {
    // Facing the car from the front: its left (+y) is on our right, up (+z) is up.
    const OrbitCamera c = front_view();
    EXPECT_GT(c.project({0, 1, 0}, kScreen).pixel.x, 500.0f);
    EXPECT_LT(c.project({0, 0, 1}, kScreen).pixel.y, 300.0f);
    // From the left side (azimuth 90): the nose (+x) is on the left.
    OrbitCamera side = c;
    side.orbit(90.0f, 0.0f);
    EXPECT_LT(side.project({1, 0, 0}, kScreen).pixel.x, 500.0f);
}

TEST(OrbitCamera, PerspectiveShrinksWithDistanceOrthographicDoesNot) {
    OrbitCamera c = front_view();
    const auto offset = [&](float x) { return c.project({x, 1, 0}, kScreen).pixel.x - 500.0f; };
    const float near_offset = offset(2.0f), far_offset = offset(-2.0f);
    EXPECT_GT(near_offset, far_offset * 1.4f);  // 12 m against 8 m from the eye
    c.projection = Projection::Orthographic;
    EXPECT_NEAR(offset(2.0f), offset(-2.0f), 1e-3f);
    // At the target's depth both projections agree, so switching keeps the size.
    const float ortho = offset(0.0f);
    c.projection = Projection::Perspective;
    EXPECT_NEAR(offset(0.0f), ortho, 1e-2f);
}

TEST(OrbitCamera, OrbitWrapsAzimuthAndClampsElevation) {
    OrbitCamera c = front_view();
    c.orbit(-30.0f, 200.0f);
    EXPECT_FLOAT_EQ(c.azimuth_deg, 330.0f);
    EXPECT_FLOAT_EQ(c.elevation_deg, OrbitCamera::kMaxElevationDeg);
    c.orbit(750.0f, -500.0f);
    EXPECT_NEAR(c.azimuth_deg, 0.0f, 1e-3f);
    EXPECT_FLOAT_EQ(c.elevation_deg, -OrbitCamera::kMaxElevationDeg);
    // Even at the clamp the view is well defined (no NaN from lookAt).
    const ScreenPoint s = c.project({0.3f, 0.2f, 0.1f}, kScreen);
    EXPECT_TRUE(std::isfinite(s.pixel.x) && std::isfinite(s.pixel.y));
}

TEST(OrbitCamera, ZoomMovesTheEyeAndRefusesNonsense) {
    OrbitCamera c = front_view();
    c.zoom(0.5f);
    EXPECT_FLOAT_EQ(c.distance, 5.0f);
    c.zoom(0.0f);
    c.zoom(-2.0f);
    c.zoom(std::numeric_limits<float>::quiet_NaN());
    EXPECT_FLOAT_EQ(c.distance, 5.0f);
    EXPECT_NEAR(glm::length(c.eye() - c.target), 5.0f, 1e-4f);
}

TEST(OrbitCamera, FrameKeepsTheWholeBoxOnScreen) {
    Bounds b;
    b.add({-2.2f, -0.9f, 0.0f});
    b.add({2.2f, 0.9f, 1.45f});
    for (float azimuth : {0.0f, 35.0f, 90.0f, 200.0f}) {
        for (Projection p : {Projection::Perspective, Projection::Orthographic}) {
            OrbitCamera c;
            c.azimuth_deg = azimuth;
            c.projection = p;
            c.frame(b, kScreen.x / kScreen.y);
            EXPECT_EQ(c.target, b.centre());
            for (int corner = 0; corner < 8; ++corner) {
                const glm::vec3 v((corner & 1) ? b.max.x : b.min.x,
                                  (corner & 2) ? b.max.y : b.min.y,
                                  (corner & 4) ? b.max.z : b.min.z);
                EXPECT_TRUE(c.project(v, kScreen).on_screen) << azimuth << " corner " << corner;
            }
        }
    }
}

TEST(OrbitCamera, PointBehindTheEyeIsNotInFront) {
    const OrbitCamera c = front_view();  // eye at x = 10
    const ScreenPoint behind = c.project({20.0f, 0.0f, 0.0f}, kScreen);
    EXPECT_FALSE(behind.in_front);
    EXPECT_FALSE(behind.on_screen);
    EXPECT_LT(behind.depth, 0.0f);
}

TEST(OrbitCamera, ProjectorMatchesTheCamera) {
    OrbitCamera c = front_view();
    c.orbit(20.0f, 15.0f);
    const Projector p(c, kScreen);
    const glm::vec3 v(0.4f, -0.7f, 1.1f);
    EXPECT_EQ(p.project(v).pixel, c.project(v, kScreen).pixel);
}

TEST(PlanCamera, ShowsA2DBoardUprightAndUnmirrored) {
    Bounds b;
    b.add({100.0f, 50.0f, 0.0f});
    b.add({900.0f, 450.0f, 0.0f});
    const OrbitCamera c = plan_camera(b, kScreen.x / kScreen.y, 0.8f);
    const ScreenPoint top_left = c.project({100.0f, 50.0f, 0.0f}, kScreen);
    const ScreenPoint bottom_right = c.project({900.0f, 450.0f, 0.0f}, kScreen);
    // x to the right, y down, as a 2D board's anchors are written.
    EXPECT_LT(top_left.pixel.x, bottom_right.pixel.x);
    EXPECT_LT(top_left.pixel.y, bottom_right.pixel.y);
    EXPECT_TRUE(top_left.on_screen);
    EXPECT_TRUE(bottom_right.on_screen);
    // 800 x 400 board pixels in 1000 x 600: the width binds, 80 % of it.
    EXPECT_NEAR(bottom_right.pixel.x - top_left.pixel.x, 800.0f, 0.5f);
    // One scale in both directions (orthographic, the tilt negligible).
    EXPECT_NEAR(bottom_right.pixel.y - top_left.pixel.y, 400.0f, 0.5f);
    EXPECT_NEAR((top_left.pixel.x + bottom_right.pixel.x) / 2.0f, 500.0f, 0.5f);
}

TEST(PlanCamera, PanFollowsThePointer) {
    Bounds b;
    b.add({0.0f, 0.0f, 0.0f});
    b.add({1000.0f, 600.0f, 0.0f});
    OrbitCamera c = plan_camera(b, kScreen.x / kScreen.y, 1.0f);
    const glm::vec3 point(300.0f, 200.0f, 0.0f);
    const glm::vec2 before = c.project(point, kScreen).pixel;
    c.pan({40.0f, -25.0f}, kScreen);
    const glm::vec2 after = c.project(point, kScreen).pixel;
    EXPECT_NEAR(after.x - before.x, 40.0f, 0.05f);
    EXPECT_NEAR(after.y - before.y, -25.0f, 0.05f);
}

}  // namespace
}  // namespace fovea::models::scene
