// The scene part of a project file (runtime/project_scene.cpp): [camera], [layout]
// and the check of the [project] model.

#include "runtime/project.h"
#include "tests/support/files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fovea::runtime {
namespace {

namespace fs = std::filesystem;

class SceneProject : public ::testing::Test {
  protected:
    fs::path write(const std::string& name, const std::string& text) {
        std::ofstream(dir_ / name) << text;
        return dir_ / name;
    }
    // The single error, as "file-name:line:col: message".
    std::string error_of(const std::string& toml) {
        const auto r = load_project(write("p.toml", toml));
        if (r) return "no error";
        EXPECT_EQ(r.error().items().size(), 1u) << r.error().str();
        const auto& d = r.error().items().front();
        return fs::path(d.file).filename().string() + ":" + std::to_string(d.line) + ":" +
               std::to_string(d.column) + ": " + d.message;
    }
    fovea::testing::TempDir dir_{"scene_test"};
};

TEST_F(SceneProject, CameraAndLayoutTablesAreRead) {
    const auto r = load_project(
        write("p.toml",
              "[camera]\nazimuth = 120\nelevation = -10\nfov = 50\n"
              "projection = \"orthographic\"\ndistance = 7.5\ntarget = [0, 0.5, 1]\n"
              "[layout]\nfill = 0.3\nmin_distance = 10\nhysteresis = 0.1\ndoi_caps_level = false\n"
              "doi_orders_levels = false\n"));
    ASSERT_TRUE(r) << r.error().str();
    EXPECT_FLOAT_EQ(r->camera.azimuth_deg, 120.0f);
    EXPECT_FLOAT_EQ(r->camera.elevation_deg, -10.0f);
    EXPECT_FLOAT_EQ(r->camera.fov_y_deg, 50.0f);
    EXPECT_EQ(r->camera.projection, models::scene::Projection::Orthographic);
    EXPECT_EQ(r->camera.distance, 7.5f);
    ASSERT_TRUE(r->camera.target.has_value());
    EXPECT_FLOAT_EQ(r->camera.target->z, 1.0f);
    EXPECT_FLOAT_EQ(r->layout.lod.fill, 0.3f);
    EXPECT_FLOAT_EQ(r->layout.spring.min_distance, 10.0f);
    EXPECT_FLOAT_EQ(r->layout.lod.hysteresis, 0.1f);
    EXPECT_FALSE(r->layout.lod.cap_by_doi);
    EXPECT_FALSE(r->layout.lod.keep_doi_order);
}

TEST_F(SceneProject, DefaultsWithoutTheTables) {
    const auto r = load_project(write("p.toml", "[project]\nname = \"x\"\n"));
    ASSERT_TRUE(r) << r.error().str();
    EXPECT_FLOAT_EQ(r->camera.azimuth_deg, 35.0f);
    EXPECT_EQ(r->camera.projection, models::scene::Projection::Perspective);
    EXPECT_FALSE(r->camera.distance.has_value());
    EXPECT_FLOAT_EQ(r->layout.lod.fill, 0.4f);
}

TEST_F(SceneProject, BadValuesNameTheirPlace) {
    EXPECT_EQ(error_of("[camera]\nelevation = 95\n"),
              "p.toml:2:13: 'elevation' in [camera] must be between -89 and 89, not 95");
    EXPECT_EQ(error_of("[camera]\nprojection = \"fisheye\"\n"),
              "p.toml:2:14: 'projection' in [camera] must be one of perspective, orthographic, not "
              "\"fisheye\"");
    EXPECT_EQ(error_of("[camera]\ndistance = 0\n"),
              "p.toml:2:12: 'distance' in [camera] must be greater than zero");
    EXPECT_EQ(error_of("[layout]\nfill = 2\n"),
              "p.toml:2:8: 'fill' in [layout] must be between 0.01 and 1, not 2");
    EXPECT_EQ(error_of("[camera]\nzoom = 2\n"),
              "p.toml:2:1: unknown key 'zoom' in [camera] (known keys: azimuth, distance, "
              "elevation, fov, projection, "
              "target)");
}

TEST_F(SceneProject, BrokenModelIsReportedWithItsOwnPosition) {
    write("car.obj", "v 0 0 0\nv 1 0 0\nl 1 9\n");
    EXPECT_EQ(error_of("[project]\nmodel = \"car.obj\"\n"),
              "car.obj:3:5: vertex index 9 is out of range (the file defines 2 vertices)");
}

TEST_F(SceneProject, AnchorsWrittenXYMakeA2DBoard) {
    const auto r = load_project(write("p.toml",
                                      "[[anchor]]\nname = \"a\"\nposition = [95, 30]\n"
                                      "[[anchor]]\nname = \"b\"\nposition = [285.5, 90]\n"));
    ASSERT_TRUE(r) << r.error().str();
    ASSERT_EQ(r->anchors.size(), 2u);
    EXPECT_TRUE(r->anchors[0].planar);
    EXPECT_EQ(r->anchors[1].position, glm::vec3(285.5f, 90.0f, 0.0f));
    EXPECT_TRUE(planar_board(*r));
    const auto demo = load_project(fs::path(FOVEA_SOURCE_DIR) / "models/demo/demo.toml");
    ASSERT_TRUE(demo);
    EXPECT_FALSE(planar_board(*demo));
}

TEST_F(SceneProject, OneBoardIsEither2DOr3D) {
    const std::string mixed = error_of(
        "[[anchor]]\nname = \"a\"\nposition = [95, 30]\n"
        "[[anchor]]\nname = \"b\"\nposition = [1, 2, 3]\n");
    EXPECT_EQ(mixed.rfind("p.toml:6:", 0), 0u) << mixed;
    EXPECT_NE(mixed.find("has 3 numbers, but the anchor at line 1 has 2"), std::string::npos)
        << mixed;
    write("car.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n");
    const std::string on_model =
        error_of("[project]\nmodel = \"car.obj\"\n[[anchor]]\nname = \"a\"\nposition = [1, 2]\n");
    EXPECT_EQ(on_model.rfind("p.toml:5:", 0), 0u) << on_model;
    EXPECT_NE(on_model.find("write [x, y, z]"), std::string::npos) << on_model;
    const std::string four = error_of("[[anchor]]\nname = \"a\"\nposition = [1, 2, 3, 4]\n");
    EXPECT_NE(four.find("must be an array of 3 numbers"), std::string::npos) << four;
    const std::string camera =
        error_of("[[anchor]]\nname = \"a\"\nposition = [1, 2]\n[camera]\nazimuth = 10\n");
    EXPECT_EQ(camera.rfind("p.toml:4:", 0), 0u) << camera;
    EXPECT_NE(camera.find("a 2D board"), std::string::npos) << camera;
}

TEST_F(SceneProject, ABackdropMakesA2DBoardWithItsPathRelativeToTheProject) {
    fs::create_directories(dir_ / "pictures");
    write("pictures/plant.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n");
    const auto r = load_project(write("p.toml",
                                      "[project]\nbackdrop = \"pictures/plant.svg\"\n"
                                      "[[anchor]]\nname = \"tank\"\nposition = [130, 200]\n"));
    ASSERT_TRUE(r) << r.error().str();
    ASSERT_TRUE(r->backdrop.has_value());
    EXPECT_EQ(*r->backdrop, dir_ / "pictures/plant.svg");
    EXPECT_EQ(r->backdrop_where.line, 2);
    EXPECT_EQ(r->backdrop_where.column, 12);
    EXPECT_TRUE(planar_board(*r));
    // A backdrop alone (no anchor yet) is a 2D board too.
    const auto bare =
        load_project(write("q.toml", "[project]\nbackdrop = \"pictures/plant.svg\"\n"));
    ASSERT_TRUE(bare) << bare.error().str();
    EXPECT_TRUE(planar_board(*bare));
}

TEST_F(SceneProject, ModelAndBackdropExcludeEachOther) {
    write("car.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n");
    write("plant.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n");
    EXPECT_EQ(error_of("[project]\nmodel = \"car.obj\"\nbackdrop = \"plant.svg\"\n"),
              "p.toml:3:12: 'model' and 'backdrop' in [project] exclude each other: a board "
              "shows either a 3D model or a 2D backdrop");
    const std::string xyz = error_of(
        "[project]\nbackdrop = \"plant.svg\"\n[[anchor]]\nname = \"a\"\nposition = [1, 2, 3]\n");
    EXPECT_EQ(xyz.rfind("p.toml:5:12: ", 0), 0u) << xyz;
    EXPECT_NE(xyz.find("write [x, y] in its pixels"), std::string::npos) << xyz;
    const std::string missing = error_of("[project]\nbackdrop = \"nowhere.svg\"\n");
    EXPECT_EQ(missing.rfind("p.toml:2:12: the backdrop '", 0), 0u) << missing;
    EXPECT_NE(missing.find("nowhere.svg' does not exist"), std::string::npos) << missing;
}

TEST_F(SceneProject, BundledDemoHasTheCarAndACamera) {
    const auto r = load_project(fs::path(FOVEA_SOURCE_DIR) / "models/demo/demo.toml");
    ASSERT_TRUE(r) << r.error().str();
    ASSERT_TRUE(r->model.has_value());
    EXPECT_EQ(r->model->filename(), "car.obj");
    EXPECT_FALSE(r->anchors.empty());
    EXPECT_DOUBLE_EQ(r->camera.azimuth_deg, 35.0);
}

}  // namespace
}  // namespace fovea::runtime
