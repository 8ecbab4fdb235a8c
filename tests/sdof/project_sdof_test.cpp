// The [sdof] section of a project file (runtime/project_sdof.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "runtime/project.h"
#include "tests/support/files.h"

namespace fovea::runtime {
namespace {

namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& text) {
    static const fovea::testing::TempDir dir("sdof_project_test");
    const fs::path file = dir / name;
    std::ofstream(file) << text;
    return file;
}

TEST(SdofProject, DefaultsWithoutASection) {
    const auto p = load_project(write("none.toml", "[project]\nname = \"x\"\n"));
    ASSERT_TRUE(p) << p.error().str();
    EXPECT_FALSE(p->sdof.present);
    EXPECT_TRUE(p->sdof.enabled);
    EXPECT_FALSE(p->sdof.board);
    EXPECT_EQ(p->sdof.passes, 3);
}

TEST(SdofProject, ReadsEveryKey) {
    const auto p = load_project(write("all.toml", R"([sdof]
enabled = true
board = true
threshold = 0.6
step = 3
max_blur = 14.5
transition = "250ms"
auto_focus = false
auto_focus_after = "30s"
window = "2min"
passes = 2
reduce_above = 0
)"));
    ASSERT_TRUE(p) << p.error().str();
    const models::display::SdofSettings& s = p->sdof;
    EXPECT_TRUE(s.present);
    EXPECT_TRUE(s.board);
    EXPECT_FLOAT_EQ(s.blur.threshold, 0.6f);
    EXPECT_FLOAT_EQ(s.blur.step, 3.0f);
    EXPECT_FLOAT_EQ(s.blur.max_blur, 14.5f);
    EXPECT_EQ(s.transition_ns, 250'000'000);
    EXPECT_FALSE(s.auto_focus);
    EXPECT_EQ(s.auto_focus_after_ns, 30'000'000'000);
    EXPECT_EQ(s.window_ns, 120'000'000'000);
    EXPECT_EQ(s.passes, 2);
    EXPECT_FLOAT_EQ(s.reduce_above, 0.0f);
    EXPECT_EQ(s.where.line, 1);
}

TEST(SdofProject, EveryBadValueIsReportedWithItsPosition) {
    const auto p = load_project(write("bad.toml", R"([sdof]
threshold = 1.5
step = 9
max_blur = 4
passes = 5
auto_focus_after = "0s"
colour = "blue"
)"));
    ASSERT_FALSE(p);
    const std::string all = p.error().str();
    EXPECT_NE(all.find("bad.toml:2:13: error: 'threshold' in [sdof] is a relevance, from 0 to 1"),
              std::string::npos)
        << all;
    EXPECT_NE(
        all.find(
            "bad.toml:4:12: error: 'max_blur' in [sdof] (4 px) must be at least 'step' (9 px)"),
        std::string::npos)
        << all;
    EXPECT_NE(all.find("bad.toml:5:10: error: 'passes' in [sdof] must be 1"), std::string::npos)
        << all;
    EXPECT_NE(
        all.find("bad.toml:6:20: error: 'auto_focus_after' in [sdof] must be longer than zero"),
        std::string::npos)
        << all;
    EXPECT_NE(all.find("bad.toml:7:1: error: unknown key 'colour' in [sdof]"), std::string::npos)
        << all;
    EXPECT_EQ(p.error().error_count(), 5u) << all;
}

}  // namespace
}  // namespace fovea::runtime
