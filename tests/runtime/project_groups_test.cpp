// [[group]] keys of the project file: level-of-detail trees with per-level instrument
// options, intervals, valid ranges, and their located errors.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "runtime/project.h"
#include "tests/support/files.h"

namespace fovea::runtime {
namespace {

namespace fs = std::filesystem;
namespace in = fovea::models::display;

class GroupKeys : public ::testing::Test {
  protected:
    models::Expected<Project, models::Diagnostics> load(const std::string& text) {
        const fs::path p = dir_ / "p.toml";
        std::ofstream(p) << text;
        return load_project(p);
    }
    // Every error as "line:col: message", one per line.
    std::string errors_of(const std::string& text) {
        const auto r = load(text);
        if (r) return "no error";
        std::string out;
        for (const auto& d : r.error().items())
            out +=
                std::to_string(d.line) + ":" + std::to_string(d.column) + ": " + d.message + "\n";
        return out;
    }

    fovea::testing::TempDir dir_{"groups_test"};
};

TEST_F(GroupKeys, LevelsAreNamesOrTablesAndGroupOptionsApplyToEveryLevel) {
    const auto r = load(R"([[group]]
name = "wheels"
signals = ["a", "b", "c", "d"]
labels = ["FL", "FR", "RL", "RR"]
decimals = 2
scale = false
valid_min = 0
valid_max = 250
valid_message = "wheel speed implausible"
levels = ["led", { kind = "numeric", base = "hex", digits = 4, scale = true }, "multibar", "bars"]
)");
    ASSERT_TRUE(r) << r.error().str();
    const models::display::GroupConfig& g = r->groups.at(0);
    EXPECT_EQ(g.levels, (std::vector<std::string>{"led", "numeric", "multibar", "bars"}));
    ASSERT_EQ(g.lod.size(), 4u);
    EXPECT_EQ(g.lod[1].level.kind, in::Kind::Numeric);
    EXPECT_EQ(g.lod[1].level.options.base, in::NumberBase::Hexadecimal);
    EXPECT_EQ(g.lod[1].level.options.digits, 4);
    EXPECT_TRUE(g.lod[1].level.options.scale);   // the level's own key wins
    EXPECT_FALSE(g.lod[2].level.options.scale);  // the group's key elsewhere
    EXPECT_EQ(g.lod[2].level.options.decimals, 2);
    EXPECT_EQ(g.lod[1].level.options.decimals, 2);
    EXPECT_TRUE(g.lod[3].level.per_source);
    EXPECT_EQ(g.lod[3].level.kind, in::Kind::Bar);
    EXPECT_EQ(g.lod[1].where.line, 10);
    EXPECT_EQ(g.labels[2], "RL");
    EXPECT_DOUBLE_EQ(g.valid.max, 250);
    EXPECT_EQ(g.valid.message, "wheel speed implausible");
}

TEST_F(GroupKeys, WithoutLevelsAGroupGetsTheDefaultTree) {
    const auto r = load(
        "[[group]]\nname = \"w\"\nsignals = [\"a\", \"b\"]\nhistory = \"30s\"\n"
        "[[group]]\nname = \"one\"\nsignals = \"a\"\n");
    ASSERT_TRUE(r) << r.error().str();
    EXPECT_EQ(r->groups[0].levels,
              (std::vector<std::string>{"led", "numeric", "multibar", "bars"}));
    EXPECT_EQ(r->groups[0].lod[2].level.options.history_ns, 30'000'000'000);
    EXPECT_EQ(r->groups[1].levels, (std::vector<std::string>{"led", "numeric", "bar"}));
}

TEST_F(GroupKeys, IntervalsForIconAndTextLevels) {
    const auto r = load(R"([[group]]
name = "oil"
signals = "oil_temp"
intervals = [{ below = 60, text = "cold", icon = "traffic-green" }, { below = 110, text = "warm", icon = "traffic-amber" }, { text = "hot", icon = "traffic-red" }]
levels = ["icon", "text"]
)");
    ASSERT_TRUE(r) << r.error().str();
    const auto& iv = r->groups[0].lod[0].level.options.intervals;
    ASSERT_EQ(iv.size(), 3u);
    EXPECT_DOUBLE_EQ(iv[1].below, 110);
    EXPECT_EQ(iv[1].icon, in::Icon::TrafficAmber);
    EXPECT_TRUE(std::isinf(iv[2].below));
    EXPECT_EQ(r->groups[0].lod[1].level.options.intervals[0].text, "cold");
}

TEST_F(GroupKeys, UnknownLevelKindIsAnErrorAtTheItem) {
    EXPECT_EQ(
        errors_of("[[group]]\nname = \"g\"\nsignals = [\"a\"]\nlevels = [\"led\", \"dial\"]\n"),
        "4:18: level 2 of [[group]] 'g': unknown kind \"dial\" (known: led, numeric, bar, gauge, "
        "icon, text, "
        "trace, multibar, multigauge, leds, numerics, bars, gauges, icons, texts)\n");
}

TEST_F(GroupKeys, UnknownKeyInALevelTableNamesTheLevel) {
    const std::string e = errors_of(
        "[[group]]\nname = \"g\"\nsignals = [\"a\"]\nlevels = [{ kind = \"bar\", colour = \"red\" "
        "}]\n");
    EXPECT_TRUE(e.starts_with("4:27: unknown key 'colour' in level 1 of [[group]] 'g'")) << e;
}

TEST_F(GroupKeys, BadOptionValuesAreLocatedErrors) {
    EXPECT_EQ(errors_of("[[group]]\nname = \"g\"\nsignals = [\"a\"]\nbase = \"oct\"\n"),
              "4:8: 'base' in [[group]] 'g' must be one of dec, hex, bin, not \"oct\"\n");
    EXPECT_EQ(errors_of("[[group]]\nname = \"g\"\nsignals = [\"a\"]\ndecimals = 12\n"),
              "4:12: 'decimals' in [[group]] 'g' must be 0 to 9\n");
    EXPECT_EQ(
        errors_of("[[group]]\nname = \"g\"\nsignals = [\"a\"]\nvalid_min = 5\nvalid_max = 1\n"),
        "5:13: [[group]] 'g': 'valid_max' must not be below 'valid_min'\n");
    EXPECT_EQ(errors_of("[[group]]\nname = \"g\"\nsignals = [\"a\", \"b\"]\nlabels = [\"A\"]\n"),
              "4:10: [[group]] 'g' has 2 signals but 1 labels\n");
}

TEST_F(GroupKeys, IconLevelsNeedIntervalsInAscendingOrder) {
    EXPECT_EQ(
        errors_of("[[group]]\nname = \"g\"\nsignals = [\"a\"]\nlevels = [\"icon\"]\n"),
        "4:11: level 1 of [[group]] 'g' (icon) needs 'intervals', on the level or the group\n");
    EXPECT_EQ(errors_of("[[group]]\nname = \"g\"\nsignals = [\"a\"]\nlevels = [\"text\"]\n"
                        "intervals = [{ below = 5, text = \"a\" }, { below = 3, text = \"b\" }, { "
                        "text = \"c\" }]\n"),
              "5:41: interval 2 of [[group]] 'g': 'below' must be greater than the previous "
              "interval's (5)\n");
    EXPECT_EQ(errors_of("[[group]]\nname = \"g\"\nsignals = [\"a\"]\nlevels = [\"text\"]\n"
                        "intervals = [{ text = \"a\" }, { text = \"b\" }]\n"),
              "5:14: interval 1 of [[group]] 'g' needs 'below' (only the last interval may leave "
              "it out)\n");
    const std::string e = errors_of(
        "[[group]]\nname = \"g\"\nsignals = [\"a\"]\nlevels = [\"icon\"]\n"
        "intervals = [{ icon = \"smiley\" }]\n");
    EXPECT_TRUE(e.starts_with(
        "5:23: interval 1 of [[group]] 'g': unknown icon \"smiley\" (known: none, traffic-off"))
        << e;
}

TEST_F(GroupKeys, BackgroundImagesAreRelativeToTheProjectAndMustExist) {
    std::ofstream(dir_ / "dial.png") << "not really a png, existence is what the loader checks";
    const auto r = load("[[group]]\nname = \"g\"\nsignals = [\"a\"]\nbackground = \"dial.png\"\n");
    ASSERT_TRUE(r) << r.error().str();
    EXPECT_EQ(r->groups[0].lod[0].level.options.background, (dir_ / "dial.png").string());
    const std::string e = errors_of(
        "[[group]]\nname = \"g\"\nsignals = [\"a\"]\nlevels = [{ kind = \"gauge\", background = "
        "\"x.png\" }]\n");
    EXPECT_TRUE(e.starts_with("4:42: level 1 of [[group]] 'g': background image '")) << e;
    EXPECT_NE(e.find("x.png' does not exist"), std::string::npos) << e;
}

}  // namespace
}  // namespace fovea::runtime
