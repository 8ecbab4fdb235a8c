// The [volume] section of a project file: keys, styles, located errors.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "runtime/project.h"

namespace fs = std::filesystem;

namespace {

fovea::models::Expected<fovea::runtime::Project, fovea::models::Diagnostics> load(
    const std::string& text) {
    const fs::path p = fs::temp_directory_path() /
                       ("fovea_volume_project_" + std::to_string(::getpid()) + ".toml");
    std::ofstream(p) << text;
    auto project = fovea::runtime::load_project(p);
    fs::remove(p);
    return project;
}

}  // namespace

TEST(ProjectVolume, ObjectsWithFocusAndContextStyles) {
    auto p = load(R"(
[volume]
phantom = 64
global = "mip"

[[volume.object]]
object = "coolant_channels"
signals = ["coolant_temp"]
focus = { mode = "surface", colour = "#2ec8e6" }
context = { mode = "contour", colour = "#808080", opacity = 0.4, contour = "depth", gradient_window = [0.1, 0.4] }

[[volume.object]]
object = 1
style = { mode = "hide" }
)");
    ASSERT_TRUE(p.has_value()) << p.error().str();
    ASSERT_TRUE(p->volume.has_value());
    const auto& v = *p->volume;
    EXPECT_EQ(v.phantom, 64);
    EXPECT_EQ(v.global, "mip");
    ASSERT_EQ(v.objects.size(), 2u);
    EXPECT_EQ(v.objects[0].object, "coolant_channels");
    EXPECT_EQ(v.objects[0].signals, std::vector<std::string>{"coolant_temp"});
    EXPECT_EQ(v.objects[0].focus->mode, "surface");
    EXPECT_NEAR((*v.objects[0].focus->colour)[2], 0xe6 / 255.0, 1e-9);
    EXPECT_EQ(*v.objects[0].context->contour, "depth");
    EXPECT_DOUBLE_EQ((*v.objects[0].context->gradient_window)[1], 0.4);
    EXPECT_EQ(v.objects[1].object, "1");
    EXPECT_EQ(v.objects[1].style->mode, "hide");
}

TEST(ProjectVolume, ErrorsNameTheLine) {
    auto p = load(
        "[volume]\nphantom = 64\n\n[[volume.object]]\nobject = 4\nsignals = \"coolant_temp\"\n"
        "focus = { mode = \"surface\" }\n");
    ASSERT_FALSE(p.has_value());
    EXPECT_NE(p.error().str().find(
                  ":4:1: error: [[volume.object]] '4' is linked to signals, so it needs both"),
              std::string::npos)
        << p.error().str();
    p = load(
        "[volume]\nphantom = 64\n[[volume.object]]\nobject = 2\nstyle = { mode = \"glow\" }\n");
    ASSERT_FALSE(p.has_value());
    EXPECT_NE(p.error().str().find(":5:"), std::string::npos) << p.error().str();
    EXPECT_NE(p.error().str().find("must be one of dvr, mip, lmip, surface, xray, contour, hide"),
              std::string::npos)
        << p.error().str();
    p = load("[volume]\nfile = \"missing.nii.gz\"\ncolor = 1\n");
    ASSERT_FALSE(p.has_value());
    EXPECT_NE(p.error().str().find(":2:"), std::string::npos) << p.error().str();
    EXPECT_NE(p.error().str().find("does not exist"), std::string::npos);
    EXPECT_NE(p.error().str().find(":3:1: error: unknown key 'color' in [volume]"),
              std::string::npos)
        << p.error().str();
    p = load("[volume]\nphantom = 64\nthresholds = [100, 50]\n");
    ASSERT_FALSE(p.has_value());
    EXPECT_NE(p.error().str().find("must be ascending"), std::string::npos) << p.error().str();
}
