// [[view]] tables (runtime/project_views.cpp, runtime/view_boards.h): what a view reads,
// what it takes from the project, the errors that tie views to groups and anchors at
// their file:line:col, the writer's round trip and saving in place.

#include "runtime/view_boards.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "runtime/project_edit.h"
#include "runtime/project_writer.h"
#include "tests/support/files.h"

namespace fovea::runtime {
namespace {

namespace fs = std::filesystem;

// A project of a 3D part (car.obj, anchors [x, y, z]) and a 2D part (plant.svg, anchors
// [x, y]), with `views` appended.
std::string two_part_project(const std::string& views) {
    return "[project]\nmodel = \"car.obj\"\n\n"
           "[[bus]]\nname = \"vehicle\"\nkind = \"sim\"\n\n"
           "[camera]\nazimuth = 120\n\n"
           "[[anchor]]\nname = \"hub\"\nposition = [1, 0, 0.3]\n\n"
           "[[anchor]]\nname = \"tank\"\nposition = [130, 200]\n\n"
           "[[group]]\nname = \"wheels\"\nsignals = [\"wheel_speed_fl\"]\nanchor = \"hub\"\n\n"
           "[[group]]\nname = \"coolant\"\nsignals = [\"coolant_temp\"]\nanchor = \"tank\"\n\n"
           "[[group]]\nname = \"drive\"\nsignals = [\"vehicle_speed\"]\n" +
           views;
}

const std::string kViews =
    "\n# the car\n[[view]]\nname = \"car\"\ngroups = [\"wheels\", \"drive\"]\n\n"
    "# the plant\n[[view]]\nname = \"plant\"\nbackdrop = \"plant.svg\"\n"
    "groups = [\"coolant\", \"drive\"]\n";

class ProjectViews : public ::testing::Test {
  protected:
    void SetUp() override {
        fs::copy_file(fs::path(FOVEA_SOURCE_DIR) / "models/demo/car.obj", dir_ / "car.obj");
        fs::copy_file(fs::path(FOVEA_SOURCE_DIR) / "models/demo/car.obj", dir_ / "truck.obj");
        std::ofstream(dir_ / "plant.svg") << "<svg/>";  // the loader only needs it to exist
    }
    fs::path write(const std::string& text) {
        std::ofstream(dir_ / "p.toml", std::ios::binary) << text;
        return dir_ / "p.toml";
    }
    // Every error, as "line:col: message" lines.
    std::string errors_of(const std::string& toml) {
        const auto r = load_project(write(toml));
        if (r) return "no error";
        std::string all;
        for (const auto& d : r.error().items())
            all +=
                std::to_string(d.line) + ":" + std::to_string(d.column) + ": " + d.message + "\n";
        return all;
    }
    fovea::testing::TempDir dir_{"views_test"};
};

TEST_F(ProjectViews, ViewsAreReadWithTheirPictureCameraAndGroups) {
    const auto p =
        load_project(write(two_part_project(
            kViews + "\n[[view]]\nname = \"truck\"\nmodel = \"truck.obj\"\n"
                     "camera = { azimuth = 200, elevation = -10, projection = \"orthographic\" }\n"
                     "groups = [\"wheels\"]\n")));
    ASSERT_TRUE(p) << p.error().str();
    ASSERT_EQ(p->views.size(), 3u);
    EXPECT_EQ(p->views[0].name, "car");
    EXPECT_FALSE(p->views[0].model);
    EXPECT_EQ(p->views[1].backdrop, dir_ / "plant.svg");
    EXPECT_EQ(p->views[1].groups, (std::vector<std::string>{"coolant", "drive"}));
    ASSERT_TRUE(p->views[2].camera);
    EXPECT_FLOAT_EQ(p->views[2].camera->azimuth_deg, 200.0f);
    EXPECT_FLOAT_EQ(p->views[2].camera->elevation_deg, -10.0f);
    EXPECT_EQ(p->views[2].camera->projection, models::scene::Projection::Orthographic);

    const auto boards = view_boards(*p);
    ASSERT_EQ(boards.size(), 3u);
    // "car" names no picture: the [project] model and [camera].
    EXPECT_EQ(boards[0].model, dir_ / "car.obj");
    EXPECT_FLOAT_EQ(boards[0].camera.azimuth_deg, 120.0f);
    EXPECT_FALSE(boards[0].planar);
    EXPECT_EQ(boards[0].groups, (std::vector<std::size_t>{0, 2}));
    // "plant" has its own backdrop: a 2D board, not the project's model.
    EXPECT_FALSE(boards[1].model);
    EXPECT_EQ(boards[1].backdrop, dir_ / "plant.svg");
    EXPECT_TRUE(boards[1].planar);
    EXPECT_EQ(boards[1].groups, (std::vector<std::size_t>{1, 2}));
    EXPECT_EQ(boards[2].model, dir_ / "truck.obj");
    EXPECT_FLOAT_EQ(boards[2].camera.azimuth_deg, 200.0f);
    EXPECT_EQ(find_view(*p, "plant"), 1u);
    EXPECT_FALSE(find_view(*p, "boat"));
}

TEST_F(ProjectViews, AProjectWithoutViewsIsOneBoardOfEveryGroup) {
    const auto p = load_project(fs::path(FOVEA_SOURCE_DIR) / "models/demo/demo.toml");
    ASSERT_TRUE(p) << p.error().str();
    const auto boards = view_boards(*p);
    ASSERT_EQ(boards.size(), 1u);
    EXPECT_EQ(boards[0].name, "");
    EXPECT_EQ(boards[0].model, p->model);
    EXPECT_EQ(boards[0].camera, p->camera);
    EXPECT_FALSE(boards[0].planar);
    EXPECT_EQ(boards[0].groups.size(), p->groups.size());
    for (std::size_t g = 0; g < boards[0].groups.size(); ++g) EXPECT_EQ(boards[0].groups[g], g);
}

TEST_F(ProjectViews, ErrorsTyingViewsToGroupsNameTheirPlace) {
    // Line 33 is the first [[view]], 37 the second (two_part_project has 31 lines).
    EXPECT_EQ(errors_of(two_part_project("\n[[view]]\nname = \"car\"\n"
                                         "groups = [\"wheels\", \"drive\", \"boat\"]\n\n"
                                         "[[view]]\nname = \"car\"\nbackdrop = \"plant.svg\"\n"
                                         "groups = [\"coolant\", \"coolant\"]\n")),
              "37:1: view 'car' is defined twice (first at line 33)\n"
              "33:1: [[view]] 'car' shows group 'boat', which no [[group]] defines\n"
              "37:1: [[view]] 'car' lists group 'coolant' twice\n");
}

TEST_F(ProjectViews, AGroupInNoViewIsAnErrorAtTheGroup) {
    EXPECT_EQ(errors_of(two_part_project(
                  "\n[[view]]\nname = \"car\"\ngroups = [\"wheels\", \"drive\"]\n")),
              "24:1: [[group]] 'coolant' is in no [[view]]: with views, every group must be in "
              "one (its alarms would show on no board); add it to a view's 'groups'\n");
}

TEST_F(ProjectViews, AViewIsEither3DOr2D) {
    // The car view (the project's model) shows the tank's [x, y] anchor.
    EXPECT_EQ(errors_of(two_part_project(
                  "\n[[view]]\nname = \"car\"\ngroups = [\"wheels\", \"coolant\", \"drive\"]\n")),
              "33:1: [[view]] 'car' shows group 'coolant', anchored to 'tank' (line 15) written "
              "[x, y], but it shows a 3D model: one view is either 3D or 2D\n");
    EXPECT_EQ(errors_of(two_part_project(
                  "\n[[view]]\nname = \"all\"\nmodel = \"truck.obj\"\nbackdrop = \"plant.svg\"\n"
                  "camera = { azimuth = 10 }\n"
                  "groups = [\"wheels\", \"coolant\", \"drive\"]\n")),
              "36:12: 'model' and 'backdrop' in [[view]] 'all' exclude each other: a view shows "
              "either a 3D model or a 2D backdrop\n"
              "33:1: [[view]] 'all' shows group 'coolant', anchored to 'tank' (line 15) written "
              "[x, y], but it shows a 3D model: one view is either 3D or 2D\n");
    EXPECT_EQ(errors_of(two_part_project(
                  "\n[[view]]\nname = \"plant\"\nbackdrop = \"plant.svg\"\n"
                  "camera = { azimuth = 10 }\ngroups = [\"wheels\", \"coolant\", \"drive\"]\n")),
              "36:10: 'camera' in [[view]] 'plant' turns a 3D model; a view of a backdrop opens "
              "framed and has no camera\n"
              "33:1: [[view]] 'plant' shows group 'wheels', anchored to 'hub' (line 11) written "
              "[x, y, z], but it shows a 2D backdrop: one view is either 3D or 2D\n");
}

TEST_F(ProjectViews, TheWriterGivesTheViewsBackWithDefaultsLeftOut) {
    const auto p = load_project(
        write(two_part_project(kViews + "\n[[view]]\nname = \"truck\"\nmodel = \"truck.obj\"\n"
                                        "camera = { azimuth = 200 }\ngroups = [\"wheels\"]\n")));
    ASSERT_TRUE(p) << p.error().str();
    const std::string text = write_project(*p, dir_);
    EXPECT_NE(text.find("[[view]]\nname = \"car\"\ngroups = [\"wheels\", \"drive\"]\n"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("[[view]]\nname = \"truck\"\nmodel = \"truck.obj\"\ncamera = { azimuth "
                        "= 200 }\ngroups = [\"wheels\"]\n"),
              std::string::npos)
        << text;
    const auto again = load_project_text(text, dir_ / "p.toml");
    ASSERT_TRUE(again) << again.error().str();
    EXPECT_EQ(*again, *p);
}

TEST_F(ProjectViews, SavingInPlaceKeepsTheViewsAndRewritesOnlyTheOneEdited) {
    const std::string original = two_part_project(kViews);
    const auto loaded = load_project(write(original));
    ASSERT_TRUE(loaded) << loaded.error().str();
    // A group edited: the views stay byte for byte, comments included.
    Project edited = *loaded;
    edited.groups[2].caption = "Drive train";
    auto text = edit_project_text(original, *loaded, edited);
    ASSERT_TRUE(text) << text.error().str();
    EXPECT_NE(text->find(kViews), std::string::npos) << *text;
    // A view's groups edited: that table is rewritten, the other and its comment kept.
    edited = *loaded;
    edited.views[1].groups = {"coolant"};
    edited.views[0].groups = {"wheels", "drive"};
    text = edit_project_text(original, *loaded, edited);
    ASSERT_TRUE(text) << text.error().str();
    EXPECT_NE(text->find("# the car\n[[view]]\nname = \"car\"\ngroups = [\"wheels\", \"drive\"]\n"),
              std::string::npos)
        << *text;
    EXPECT_NE(text->find("# the plant\n[[view]]\nname = \"plant\"\nbackdrop = \"plant.svg\"\n"
                         "groups = [\"coolant\"]\n"),
              std::string::npos)
        << *text;
    const auto reread = load_project_text(*text, loaded->file);
    ASSERT_TRUE(reread) << reread.error().str();
    EXPECT_EQ(reread->views, edited.views);
}

}  // namespace
}  // namespace fovea::runtime
