// Where signals dropped on a 3D board (and anchors dragged on it) land: on the model's
// faces under the pointer, the face nearest the camera (issue #20 item 5), on the cube of
// tests/data/scene/cube.obj ([-1, 1]^3, six quads: its wireframe has no edge across a
// face, so the middle of a face is far from every edge).

#include "runtime/app/board/drop_point.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "models/scene/obj_loader.h"

namespace fovea::runtime::app::board {
namespace {

using models::scene::OrbitCamera;

const glm::vec2 kScreen(800.0f, 600.0f);

BoardContent cube_content(bool with_faces) {
    const auto cube = models::scene::load_obj(std::filesystem::path(FOVEA_SOURCE_DIR) /
                                              "tests/data/scene/cube.obj")
                          .value();
    BoardContent content;
    content.mesh = cube.mesh;
    if (with_faces)
        content.occlusion =
            AnchorOcclusion(models::scene::TriangleBvh(cube.mesh.vertices, cube.triangles));
    return content;
}

OrbitCamera camera(float azimuth_deg, float elevation_deg,
                   models::scene::Projection projection = models::scene::Projection::Perspective) {
    OrbitCamera c;
    c.target = glm::vec3(0.0f);
    c.distance = 6.0f;
    c.azimuth_deg = azimuth_deg;
    c.elevation_deg = elevation_deg;
    c.projection = projection;
    return c;
}

glm::vec2 pixel_of(const OrbitCamera& c, glm::vec3 world) {
    return c.project(world, kScreen).pixel;
}

TEST(DropPoint, ADropOnTheMiddleOfAFaceLandsOnThatFaceUnderThePointer) {
    const BoardContent content = cube_content(true);
    for (auto projection :
         {models::scene::Projection::Perspective, models::scene::Projection::Orthographic}) {
        const OrbitCamera c = camera(0.0f, 0.0f, projection);  // facing the +x face
        const auto middle = drop_point(content, c, kScreen, kScreen * 0.5f);
        ASSERT_TRUE(middle) << "no edge is near, but the face is there";
        EXPECT_NEAR(middle->x, 1.0f, 1e-4f) << "the facing face, not the one behind it";
        EXPECT_NEAR(middle->y, 0.0f, 1e-4f);
        EXPECT_NEAR(middle->z, 0.0f, 1e-4f);
        const glm::vec2 off_centre = pixel_of(c, {1.0f, 0.4f, -0.3f});
        const auto there = drop_point(content, c, kScreen, off_centre);
        ASSERT_TRUE(there);
        EXPECT_NEAR(there->x, 1.0f, 1e-4f);
        EXPECT_LT(glm::distance(pixel_of(c, *there), off_centre), 0.5f) << "under the pointer";
    }
}

TEST(DropPoint, SeenAtAnAngleTheNearestVisibleFaceIsPicked) {
    const BoardContent content = cube_content(true);
    const OrbitCamera c = camera(30.0f, 20.0f);
    const glm::vec3 eye = c.eye();
    int picked = 0;
    for (float x = 250.0f; x <= 550.0f; x += 50.0f)
        for (float y = 150.0f; y <= 450.0f; y += 50.0f) {
            const auto p = drop_point(content, c, kScreen, {x, y});
            if (!p) continue;
            ++picked;
            EXPECT_LT(glm::distance(pixel_of(c, *p), glm::vec2(x, y)), 0.5f);
            // On the surface, on a face that faces the eye.
            const int axis = std::abs(p->x) >= std::abs(p->y) && std::abs(p->x) >= std::abs(p->z)
                                 ? 0
                                 : (std::abs(p->y) >= std::abs(p->z) ? 1 : 2);
            EXPECT_NEAR(std::abs((*p)[axis]), 1.0f, 1e-4f);
            EXPECT_GT((*p)[axis] * eye[axis], 1.0f) << x << "," << y << ": a face turned away";
        }
    EXPECT_GT(picked, 20) << "the cube covers the middle of the screen";
}

TEST(DropPoint, OffTheModelNothingIsPicked) {
    const BoardContent content = cube_content(true);
    EXPECT_FALSE(drop_point(content, camera(0.0f, 0.0f), kScreen, {5.0f, 5.0f}));
    // A camera turned away from the model: nothing behind it is picked.
    OrbitCamera away = camera(0.0f, 0.0f);
    away.target = glm::vec3(-8.0f, 0.0f, 0.0f);  // the eye at x = -2 looks along -x
    EXPECT_FALSE(drop_point(content, away, kScreen, kScreen * 0.5f));
}

TEST(DropPoint, AModelOfLinesOnlyIsPickedOnItsEdges) {
    const BoardContent content = cube_content(false);
    const OrbitCamera c = camera(0.0f, 0.0f);
    EXPECT_FALSE(drop_point(content, c, kScreen, kScreen * 0.5f)) << "no edge near the middle";
    const glm::vec2 corner = pixel_of(c, {1.0f, 1.0f, 1.0f});
    const auto p = drop_point(content, c, kScreen, corner + glm::vec2(3.0f, 0.0f));
    ASSERT_TRUE(p) << "within the pick radius of the front face's corner";
    EXPECT_LT(glm::distance(pixel_of(c, *p), corner + glm::vec2(3.0f, 0.0f)), 0.5f);
}

}  // namespace
}  // namespace fovea::runtime::app::board
