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
    const auto r = load_project(write(
        "p.toml",
        "[camera]\nazimuth = 120\nelevation = -10\nfov = 50\n"
        "projection = \"orthographic\"\ndistance = 7.5\ntarget = [0, 0.5, 1]\n"
        "[layout]\nfill = 0.3\nmin_distance = 10\nhysteresis = 0.1\ndoi_caps_level = false\n"));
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
