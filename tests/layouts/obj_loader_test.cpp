#include "models/scene/obj_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

namespace fovea::models::scene {
namespace {

// A 2 m cube written as six quads: 8 corners, 24 face edges, each edge shared by
// two faces.
constexpr const char* kCube =
    "# cube\n"
    "mtllib cube.mtl\n"
    "v 0 2 2\nv 0 0 2\nv 2 0 2\nv 2 2 2\nv 0 2 0\nv 0 0 0\nv 2 0 0\nv 2 2 0\n"
    "g front\nusemtl white\nf 1 2 3 4\n"
    "g back\nf 8 7 6 5\n"
    "g right\nf 4 3 7 8\n"
    "g top\nf 5 1 4 8\n"
    "g left\nf 5 6 2 1\n"
    "g bottom\nf 2 6 7 3\n";

ObjModel parse_ok(std::string_view text) {
    auto r = parse_obj(text, "t.obj");
    EXPECT_TRUE(r) << (r ? "" : r.error().str());
    return r ? std::move(r).value() : ObjModel{};
}

// The single error `text` produces, as "line:col: message".
std::string error_of(std::string_view text) {
    auto r = parse_obj(text, "t.obj");
    if (r) return "no error";
    const auto& items = r.error().items();
    EXPECT_EQ(items.size(), 1u) << r.error().str();
    EXPECT_EQ(items.front().file, "t.obj");
    return std::to_string(items.front().line) + ":" + std::to_string(items.front().column) + ": " +
           items.front().message;
}

TEST(ObjLoader, CubeFacesBecomeTwelveUniqueEdges) {
    const ObjModel m = parse_ok(kCube);
    ASSERT_EQ(m.mesh.vertices.size(), 8u);
    EXPECT_EQ(m.mesh.vertices[2], glm::vec3(2, 0, 2));
    EXPECT_EQ(m.mesh.edges.size(), 12u);
    EXPECT_EQ(m.stats.faces, 6u);
    EXPECT_EQ(m.stats.duplicate_edges, 12u);
    // mtllib, 6 g, usemtl: counted, not dropped silently.
    EXPECT_EQ(m.stats.ignored_statements, 8u);
    for (const auto& e : m.mesh.edges) {
        EXPECT_LT(e[0], e[1]);
        // Cube edges join corners that differ in exactly one coordinate.
        const glm::vec3 d = glm::abs(m.mesh.vertices[e[0]] - m.mesh.vertices[e[1]]);
        EXPECT_EQ((d.x > 0) + (d.y > 0) + (d.z > 0), 1);
    }
    EXPECT_TRUE(std::is_sorted(m.mesh.edges.begin(), m.mesh.edges.end()));
}

TEST(ObjLoader, PolylineIsOpenAndFaceIsClosed) {
    const ObjModel line = parse_ok("v 0 0 0\nv 1 0 0\nv 1 1 0\nl 1 2 3\n");
    EXPECT_EQ(line.mesh.edges, (std::vector<std::array<std::uint32_t, 2>>{{0, 1}, {1, 2}}));
    EXPECT_EQ(line.stats.polylines, 1u);
    const ObjModel tri = parse_ok("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
    EXPECT_EQ(tri.mesh.edges, (std::vector<std::array<std::uint32_t, 2>>{{0, 1}, {0, 2}, {1, 2}}));
}

TEST(ObjLoader, ReferenceFormsAndNegativeIndices) {
    // v, v/vt, v/vt/vn, v//vn; -1 is the latest vertex.
    const ObjModel m = parse_ok(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
        "f 1/1/1 2/1/1 3//1\n"
        "f -4 -2/1 -1\n");
    EXPECT_EQ(m.mesh.edges.size(), 5u);  // triangles 012 and 023 share 0-2
    EXPECT_EQ(m.stats.duplicate_edges, 1u);
    EXPECT_EQ(m.stats.ignored_statements, 2u);
}

TEST(ObjLoader, ContinuationCommentsCrLfAndSigns) {
    const ObjModel m =
        parse_ok("v +1.5 -2 3e-1 # a comment\r\nv 0 0 0\r\nv 1 \\\n 1 1\r\nf 1 2 \\\r\n 3\r\n");
    ASSERT_EQ(m.mesh.vertices.size(), 3u);
    EXPECT_FLOAT_EQ(m.mesh.vertices[0].x, 1.5f);
    EXPECT_FLOAT_EQ(m.mesh.vertices[0].z, 0.3f);
    EXPECT_EQ(m.mesh.vertices[2], glm::vec3(1, 1, 1));
    EXPECT_EQ(m.mesh.edges.size(), 3u);
}

TEST(ObjLoader, ForwardReferenceIsResolvedAtTheEnd) {
    const ObjModel m = parse_ok("l 1 2\nv 0 0 0\nv 1 0 0\n");
    EXPECT_EQ(m.mesh.edges.size(), 1u);
}

TEST(ObjLoader, DegenerateEdgesAreCountedAndDropped) {
    const ObjModel m = parse_ok("v 0 0 0\nv 1 0 0\nl 1 1 2\np 1\n");
    EXPECT_EQ(m.mesh.edges.size(), 1u);
    EXPECT_EQ(m.stats.degenerate_edges, 1u);
    EXPECT_EQ(m.stats.points, 1u);
}

TEST(ObjLoader, BadCoordinateNamesLineAndColumn) {
    EXPECT_EQ(error_of("v 0 0 0\nv 1 abc 0\n"),
              "2:5: expected a number for the y coordinate, got 'abc'");
    EXPECT_EQ(error_of("v 0 0 nan\n"), "1:7: expected a number for the z coordinate, got 'nan'");
}

TEST(ObjLoader, WrongCountsAreErrors) {
    EXPECT_EQ(error_of("v 1 2\n"), "1:1: a vertex needs 3 coordinates (v x y z [w]), got 2");
    EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\n  f 1 2\n"),
              "3:3: a face needs at least 3 vertices, got 2");
    EXPECT_EQ(error_of("v 0 0 0\nl 1\n"), "2:1: a line needs at least 2 vertices, got 1");
}

TEST(ObjLoader, BadIndicesPointAtTheReference) {
    EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nl 1 0\n"),
              "3:5: vertex index 0 is invalid (OBJ indices start at 1; negative ones count back)");
    EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nl 1 -3\n"),
              "3:5: relative vertex index -3 reaches before the first vertex (2 defined so far)");
    EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nl 1\\\n 7\n"),
              "4:2: vertex index 7 is out of range (the file defines 2 vertices)");
    EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3/1/1/1\n"),
              "4:7: malformed vertex reference '3/1/1/1' (expected v, v/vt, v/vt/vn or v//vn)");
    EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nl 1 2/1/1\n"),
              "3:5: malformed vertex reference '2/1/1' (expected v or v/vt)");
    EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nl 1 x\n"), "3:5: expected a vertex index, got 'x'");
}

TEST(ObjLoader, UnknownStatementIsAnError) {
    EXPECT_EQ(error_of("v 0 0 0\nvx 1 2 3\n"), "2:1: unknown OBJ statement 'vx'");
}

TEST(ObjLoader, EveryErrorIsReportedUpToTheCap) {
    auto r = parse_obj("v a 0 0\nv 0 b 0\nfoo\n", "t.obj");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().error_count(), 3u);
    std::string many;
    for (std::size_t i = 0; i < kMaxObjErrors + 7; ++i) many += "bad\n";
    auto capped = parse_obj(many, "t.obj");
    ASSERT_FALSE(capped);
    EXPECT_EQ(capped.error().error_count(), kMaxObjErrors + 1);
    EXPECT_EQ(capped.error().items().back().message, "7 more errors not shown");
}

TEST(ObjLoader, MissingFileIsReported) {
    auto r = load_obj("/nonexistent/fovea/model.obj");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().items().front().str(), "/nonexistent/fovea/model.obj: error: no such file");
}

TEST(ObjLoader, LoadsFromDisk) {
    const auto path = std::filesystem::temp_directory_path() /
                      ("fovea_obj_" + std::to_string(::getpid()) + ".obj");
    std::ofstream(path) << kCube;
    auto r = load_obj(path);
    std::filesystem::remove(path);
    ASSERT_TRUE(r) << r.error().str();
    EXPECT_EQ(r->mesh.edges.size(), 12u);
}

// The bundled demo car: loads cleanly, and its wheels sit where demo.toml anchors them.
TEST(ObjLoader, BundledCarMatchesTheDemoAnchors) {
    auto r = load_obj(std::filesystem::path(FOVEA_SOURCE_DIR) / "models/demo/car.obj");
    ASSERT_TRUE(r) << r.error().str();
    const Bounds b = r->mesh.bounds();
    EXPECT_NEAR(b.min.z, 0.0f, 1e-3f);   // standing on the ground
    EXPECT_GT(b.max.x - b.min.x, 4.0f);  // a car's length, x forward
    EXPECT_LT(b.max.y - b.min.y, 2.0f);  // narrower than long
    EXPECT_GT(b.max.z, 1.3f);            // with a cabin
    EXPECT_GT(r->mesh.edges.size(), 200u);
    // Each wheel anchor is the centre of a ring of rim vertices 0.32 m away.
    for (const glm::vec3 hub : {glm::vec3(1.35f, 0.78f, 0.32f), glm::vec3(-1.35f, -0.78f, 0.32f)}) {
        int on_rim = 0;
        for (const glm::vec3& v : r->mesh.vertices) {
            const glm::vec2 d(v.x - hub.x, v.z - hub.z);
            if (std::abs(std::abs(v.y - hub.y) - 0.1f) < 1e-3f &&
                std::abs(glm::length(d) - 0.32f) < 1e-3f)
                ++on_rim;
        }
        EXPECT_EQ(on_rim, 40) << hub.x << "," << hub.y;  // two rims of 20
    }
}

}  // namespace
}  // namespace fovea::models::scene
