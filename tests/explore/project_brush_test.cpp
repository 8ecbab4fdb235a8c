// [[brush]] in a project file (runtime/project_brushes.cpp) and its writer: every
// project these tests load is also written and read back (FOVEA_CHECK_WRITER=1).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "runtime/project.h"
#include "runtime/project_writer.h"
#include "tests/support/files.h"

namespace fovea::runtime {
namespace {

namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& text) {
    static const fovea::testing::TempDir dir("explore_project_test");
    const fs::path file = dir / name;
    std::ofstream(file) << text;
    return file;
}

TEST(BrushProject, ReadsNamedBrushesInOrder) {
    const auto p = load_project(write("brushes.toml", R"toml([[brush]]
name = "hot"
expr = "range(coolant, 95, 130, 5)"

[[brush]]
name = "hot and slow"
expr = "and(range(coolant, 95, 130, 5), range(\"engine speed\", 0, 1200))"
)toml"));
    ASSERT_TRUE(p) << p.error().str();
    ASSERT_EQ(p->brushes.size(), 2u);
    EXPECT_EQ(p->brushes[0].name, "hot");
    EXPECT_EQ(p->brushes[0].expr, "range(coolant, 95, 130, 5)");
    EXPECT_EQ(p->brushes[1].name, "hot and slow");
    EXPECT_EQ(p->brushes[1].where.line, 5);
}

TEST(BrushProject, SaveAndLoadGiveTheSameBrushes) {
    const auto p = load_project(write("saved.toml", R"toml([[brush]]
name = "quoted \"name\""
expr = "or(angle(a, b, -45, -10), not(range(a, 0, 1)))"
)toml"));
    ASSERT_TRUE(p) << p.error().str();
    const fovea::testing::TempDir dir("explore_project_save");
    const fs::path file = dir / "again.toml";
    ASSERT_TRUE(save_project(*p, file).has_value());
    const auto again = load_project(file);
    ASSERT_TRUE(again) << again.error().str();
    EXPECT_EQ(again->brushes, p->brushes);
    EXPECT_EQ(again->brushes[0].name, "quoted \"name\"");
    // Without brushes the writer writes no [[brush]].
    const auto none = load_project(write("none.toml", "[project]\nname = \"x\"\n"));
    ASSERT_TRUE(none);
    EXPECT_EQ(write_project(*none, dir.path()).find("brush"), std::string::npos);
}

TEST(BrushProject, BadExpressionIsLocatedInTheFileAndTheExpression) {
    const auto p = load_project(write("bad.toml", R"toml([[brush]]
name = "hot"
expr = "range(coolant, 130, 95)"
)toml"));
    ASSERT_FALSE(p);
    EXPECT_NE(p.error().str().find("bad.toml:3:8: error: [[brush]] 'hot': expr:16: error: range() "
                                   "low (130) is above high (95)"),
              std::string::npos)
        << p.error().str();
}

TEST(BrushProject, NamesAreRequiredAndUnique) {
    const auto p = load_project(write("twice.toml", R"toml([[brush]]
name = "hot"
expr = "range(a, 0, 1)"

[[brush]]
name = "hot"
expr = "range(a, 1, 2)"

[[brush]]
expr = "range(a, 1, 2)"
)toml"));
    ASSERT_FALSE(p);
    const std::string e = p.error().str();
    EXPECT_NE(e.find("twice.toml:5:1: error:"), std::string::npos) << e;
    EXPECT_NE(e.find("'hot'"), std::string::npos) << e;
    EXPECT_NE(e.find("twice.toml:9:1: error:"), std::string::npos) << e;
    EXPECT_NE(e.find("'name'"), std::string::npos) << e;
}

}  // namespace
}  // namespace fovea::runtime
