#include "models/scene/triangle_bvh.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "models/scene/obj_loader.h"

namespace fovea::models::scene {
namespace {

// tests/data/scene/cube.obj: the cube [-1, 1]^3 as six quads.
const ObjModel& cube() {
    static const ObjModel model =
        load_obj(std::filesystem::path(FOVEA_SOURCE_DIR) / "tests/data/scene/cube.obj").value();
    return model;
}

TriangleBvh cube_bvh() {
    return TriangleBvh(cube().mesh.vertices, cube().triangles);
}

const glm::vec3 kEye{5.0f, 0.0f, 0.0f};  // in front of the +x face
constexpr float kMargin = 0.01f;

TEST(ObjTriangles, EachQuadOfTheCubeIsFannedIntoTwoTriangles) {
    EXPECT_EQ(cube().stats.faces, 6u);
    ASSERT_EQ(cube().triangles.size(), 12u);
    // f 2 3 7 6 (0-based 1 2 6 5): fanned from its first vertex.
    EXPECT_EQ(cube().triangles[0], (std::array<std::uint32_t, 3>{1, 2, 6}));
    EXPECT_EQ(cube().triangles[1], (std::array<std::uint32_t, 3>{1, 6, 5}));
}

TEST(ObjTriangles, APentagonGivesThreeAndAPolylineNone) {
    const auto model =
        parse_obj("v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\nl 1 3 5\n", "t.obj")
            .value();
    ASSERT_EQ(model.triangles.size(), 3u);
    EXPECT_EQ(model.triangles[2], (std::array<std::uint32_t, 3>{0, 3, 4}));
}

TEST(TriangleBvh, TheCubesTwelveTrianglesAreKept) {
    const TriangleBvh bvh = cube_bvh();
    EXPECT_EQ(bvh.triangle_count(), 12u);
    EXPECT_EQ(bvh.bounds().min, glm::vec3(-1.0f));
    EXPECT_EQ(bvh.bounds().max, glm::vec3(1.0f));
}

TEST(TriangleBvh, APointInFrontOfTheCubeIsNotBlocked) {
    EXPECT_FALSE(cube_bvh().blocks(kEye, {3.0f, 0.2f, -0.3f}, kMargin));
}

TEST(TriangleBvh, APointBehindTheCubeIsBlocked) {
    EXPECT_TRUE(cube_bvh().blocks(kEye, {-3.0f, 0.2f, -0.3f}, kMargin));
}

TEST(TriangleBvh, APointInsideTheCubeIsBlockedByTheFaceItLiesBehind) {
    EXPECT_TRUE(cube_bvh().blocks(kEye, {0.0f, 0.0f, 0.0f}, kMargin));
    // Just under the facing surface, deeper than the margin.
    EXPECT_TRUE(cube_bvh().blocks(kEye, {1.0f - 2.0f * kMargin, 0.5f, 0.5f}, kMargin));
}

TEST(TriangleBvh, APointOnTheFacingSurfaceIsNotHiddenByItsOwnFace) {
    EXPECT_FALSE(cube_bvh().blocks(kEye, {1.0f, 0.5f, 0.5f}, kMargin));
    // On the diagonal the two triangles of the quad share.
    EXPECT_FALSE(cube_bvh().blocks(kEye, {1.0f, 0.25f, 0.25f}, kMargin));
    // Within the margin under it (a picked point's rounding).
    EXPECT_FALSE(cube_bvh().blocks(kEye, {1.0f - 0.5f * kMargin, 0.5f, 0.5f}, kMargin));
}

TEST(TriangleBvh, APointOnTheFarSurfaceIsHiddenByTheNearOne) {
    EXPECT_TRUE(cube_bvh().blocks(kEye, {-1.0f, 0.5f, 0.5f}, kMargin));
}

TEST(TriangleBvh, ASegmentPassingBesideTheCubeIsNotBlocked) {
    EXPECT_FALSE(cube_bvh().blocks(kEye, {-3.0f, 5.0f, 0.0f}, kMargin));
    EXPECT_FALSE(cube_bvh().blocks({5.0f, 1.5f, 0.0f}, {-5.0f, 1.5f, 0.0f}, kMargin));
}

TEST(TriangleBvh, ASegmentAlongAnAxisCrossesTheSlabsOfItsParallelAxes) {
    // Direction (0, 0, -1): the x and y slabs see a zero component (inf in the inverse).
    EXPECT_TRUE(cube_bvh().blocks({0.5f, 0.5f, 5.0f}, {0.5f, 0.5f, -5.0f}, kMargin));
    EXPECT_FALSE(cube_bvh().blocks({1.5f, 0.5f, 5.0f}, {1.5f, 0.5f, -5.0f}, kMargin));
}

TEST(TriangleBvh, DegenerateTrianglesAndAnEmptyModelHideNothing) {
    const std::vector<glm::vec3> vertices{{0, -1, -1}, {0, 1, 1}, {0, 2, 2}};
    const std::vector<std::array<std::uint32_t, 3>> collinear{{0, 1, 2}};
    const TriangleBvh bvh(vertices, collinear);
    EXPECT_TRUE(bvh.empty());
    EXPECT_FALSE(bvh.blocks(kEye, {-5.0f, 0.0f, 0.0f}, kMargin));
    EXPECT_FALSE(TriangleBvh().blocks(kEye, {-5.0f, 0.0f, 0.0f}, kMargin));
}

TEST(TriangleBvh, ASegmentShorterThanTheMarginIsNeverBlocked) {
    EXPECT_FALSE(cube_bvh().blocks({1.0f, 0.0f, 0.0f}, {1.0f - kMargin, 0.0f, 0.0f}, kMargin));
}

// The tree against every triangle tested alone (a one-triangle BVH is a single leaf):
// a traversal that skipped a box it should enter would answer differently.
TEST(TriangleBvh, TheTreeAnswersAsTestingEveryTriangle) {
    std::mt19937 random(20);
    std::uniform_real_distribution<float> coordinate(-10.0f, 10.0f);
    std::uniform_real_distribution<float> offset(-0.8f, 0.8f);
    std::vector<glm::vec3> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    for (std::uint32_t i = 0; i < 2000; ++i) {
        const glm::vec3 centre(coordinate(random), coordinate(random), coordinate(random));
        for (int k = 0; k < 3; ++k)
            vertices.push_back(centre + glm::vec3(offset(random), offset(random), offset(random)));
        triangles.push_back({3 * i, 3 * i + 1, 3 * i + 2});
    }
    const TriangleBvh tree(vertices, triangles);
    ASSERT_EQ(tree.triangle_count(), triangles.size());
    std::vector<TriangleBvh> alone;
    for (const auto& t : triangles)
        alone.emplace_back(vertices, std::span<const std::array<std::uint32_t, 3>>(&t, 1));
    int blocked = 0;
    for (int s = 0; s < 300; ++s) {
        const glm::vec3 from(coordinate(random), coordinate(random), coordinate(random));
        const glm::vec3 to(coordinate(random), coordinate(random), coordinate(random));
        bool any = false;
        for (const TriangleBvh& one : alone) any = any || one.blocks(from, to, kMargin);
        EXPECT_EQ(tree.blocks(from, to, kMargin), any) << "segment " << s;
        blocked += any;
    }
    // Both answers occur, so the comparison means something.
    EXPECT_GT(blocked, 30);
    EXPECT_LT(blocked, 270);

    // The nearest hit too: the smallest of the triangles' own.
    int hits = 0;
    for (int s = 0; s < 300; ++s) {
        const glm::vec3 from(coordinate(random), coordinate(random), coordinate(random));
        const glm::vec3 to(coordinate(random), coordinate(random), coordinate(random));
        std::optional<float> nearest;
        for (const TriangleBvh& one : alone)
            if (const auto t = one.first_hit(from, to); t && (!nearest || *t < *nearest))
                nearest = t;
        EXPECT_EQ(tree.first_hit(from, to), nearest) << "segment " << s;
        hits += nearest.has_value();
    }
    EXPECT_GT(hits, 30);
}

TEST(TriangleBvh, TheFirstHitIsTheFaceNearestTheStart) {
    const auto t = cube_bvh().first_hit(kEye, -kEye);  // through the cube along -x
    ASSERT_TRUE(t);
    EXPECT_NEAR(*t, 0.4f, 1e-6f) << "the +x face at x = 1, not the -x face behind it";
    const auto back = cube_bvh().first_hit(-kEye, kEye);
    ASSERT_TRUE(back);
    EXPECT_NEAR(*back, 0.4f, 1e-6f);
    EXPECT_FALSE(cube_bvh().first_hit(kEye, {3.0f, 0.0f, 0.0f})) << "short of the cube";
    EXPECT_FALSE(cube_bvh().first_hit({5.0f, 3.0f, 0.0f}, {-5.0f, 3.0f, 0.0f})) << "beside it";
    EXPECT_FALSE(TriangleBvh().first_hit(kEye, -kEye));
}

}  // namespace
}  // namespace fovea::models::scene
