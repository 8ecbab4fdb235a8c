// Saving in place end to end: the board `fovea render --layout` lays out for a project
// saved in place is the one it lays out for the same edited project written whole by
// Save as (save_project()), and an unedited save lays out as the original did.

#include <gtest/gtest.h>

#include <filesystem>

#include "runtime/project_edit.h"
#include "runtime/project_writer.h"
#include "tests/support/command.h"
#include "tests/support/files.h"

namespace fovea::runtime {
namespace {

namespace fs = std::filesystem;

// The layout of `project` at 20 s of its simulated drive.
std::string layout_of(const fs::path& project, const fs::path& json) {
    const auto r =
        fovea::testing::run_command(std::string(FOVEA_BIN) + " render '" + project.string() +
                                    "' --at 20s --size 1280x720 --out '" + json.string() +
                                    ".png' --layout '" + json.string() + "'");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return fovea::testing::read_file(json);
}

TEST(ProjectEditCli, SavedInPlaceLaysOutAsTheEditedProjectWrittenWhole) {
    const fovea::testing::TempDir dir{"project_edit_cli"};
    const fs::path data = fs::path(FOVEA_SOURCE_DIR) / "tests/data/edit";
    const fs::path file = dir / "commented.toml";
    fs::copy_file(data / "commented.toml", file);
    fs::copy_file(fs::path(FOVEA_SOURCE_DIR) / "models/demo/car.obj", dir / "car.obj");
    const std::string original = fovea::testing::read_file(file);
    const std::string before = layout_of(file, dir / "before.json");
    ASSERT_FALSE(before.empty());
    auto loaded = load_project(file);
    ASSERT_TRUE(loaded) << loaded.error().str();

    const auto unchanged = save_in_place(original, *loaded, *loaded);
    ASSERT_TRUE(unchanged) << unchanged.error().str();
    EXPECT_EQ(layout_of(file, dir / "unchanged.json"), before);

    Project edited = *loaded;
    for (auto& a : edited.anchors)
        if (a.name == "wheel_rl") a.position = {-0.9f, 0.78f, 0.32f};
    edited.groups[1].caption = "Tyres";
    edited.groups.erase(edited.groups.begin() + 2);  // electrical
    const auto saved = save_in_place(original, *loaded, edited);
    ASSERT_TRUE(saved) << saved.error().str();
    const fs::path whole = dir / "whole.toml";
    ASSERT_TRUE(save_project(edited, whole));
    const std::string after = layout_of(file, dir / "after.json");
    EXPECT_EQ(after, layout_of(whole, dir / "whole.json"));
    EXPECT_NE(after, before);
}

}  // namespace
}  // namespace fovea::runtime
