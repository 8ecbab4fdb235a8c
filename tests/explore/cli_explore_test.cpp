// `fovea explore` and `fovea render --panel explore` as a user runs them, on a real
// NMEA 2000 log (tests/data/explore/autopilot.toml): the items and intervals must be
// those that tests/data/explore/expected/intervals_by_hand.py works out from the frames
// without fovea.

#include <gtest/gtest.h>
#include <QImage>

#include <filesystem>
#include <string>

#include "tests/support/command.h"
#include "tests/support/files.h"

namespace {

namespace fs = std::filesystem;
using fovea::testing::CommandResult;
using fovea::testing::Stderr;

const std::string kData = std::string(FOVEA_SOURCE_DIR) + "/tests/data/";
const std::string kProject = kData + "explore/autopilot.toml";
const std::string kLog = kData + "can/logs/canboat__candumpSample3.txt";

CommandResult explore(const std::string& args, Stderr err = Stderr::Dropped) {
    return fovea::testing::run_command(
        std::string(FOVEA_BIN) + " explore " + kProject + " --log " + kLog + " " + args, err);
}

TEST(CliExplore, IntervalsAreTheRunsOfFocusedItems) {
    const auto r = explore("--signals rate --brush 'range(rate, -1, -0.002)' --intervals");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_EQ(r.output,
              fovea::testing::read_file(kData + "explore/expected/turning_to_port.intervals.csv"));
}

TEST(CliExplore, ItemsAreEveryGridTimeWithItsDoi) {
    const fovea::testing::TempDir dir("cli_explore");
    const fs::path items = dir.path() / "items.csv";
    const auto r = explore("--signals rate --rate 10Hz --brush 'range(rate, -1, -0.002)' --items " +
                           items.string());
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_EQ(fovea::testing::read_file(items),
              fovea::testing::read_file(kData + "explore/expected/turning_to_port.items.csv"));
}

TEST(CliExplore, ABrushOfTheProjectByName) {
    // The project's "turning to port" is the smooth range(rate, -1, -0.002, 0.001): its
    // intervals hold the sharp brush's and reach further.
    const auto r = explore("--signals rate,heading --brush 'turning to port' --intervals");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_EQ(r.output.rfind("from,to,doi_max\n", 0), 0u) << r.output;
    EXPECT_NE(r.output.find(",1\n"), std::string::npos) << r.output;
    EXPECT_NE(r.output,
              fovea::testing::read_file(kData + "explore/expected/turning_to_port.intervals.csv"));
}

TEST(CliExplore, SlowerRateGivesFewerItems) {
    const auto r = explore("--signals rate --rate 2Hz --brush 'range(rate, -1, 1)'");
    EXPECT_EQ(r.exit_code, 0);
    // 1502984866.5 .. 1502984883.5 every 0.5 s, plus the header.
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 36);
    EXPECT_EQ(r.output.rfind("time,doi\n1502984866.500000,1\n1502984867.000000,1\n", 0), 0u);
}

TEST(CliExplore, BadExpressionIsLocatedByColumn) {
    const auto r = explore("--signals rate --brush 'and(range(rate, -1, 0))'", Stderr::Merged);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("expr:23: error: and() takes two brushes: too few arguments"),
              std::string::npos)
        << r.output;
}

TEST(CliExplore, BrushOnASignalThatIsNotAnAxis) {
    const auto r = explore("--signals rate --brush 'range(heading, 0, 1)'", Stderr::Merged);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("expr:7: error: 'heading' is not one of the explored signals (rate)"),
              std::string::npos)
        << r.output;
}

TEST(CliExplore, UnknownSignalIsNamed) {
    const auto r = explore("--signals rate,nope --brush 'range(rate, 0, 1)'", Stderr::Merged);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("no signal 'nope' in"), std::string::npos) << r.output;
}

// Headless, a brush is needed (the window starts without one).
TEST(CliExplore, NoBrushIsAUsageErrorWithoutTheWindow) {
    const auto r = explore("--signals rate", Stderr::Merged);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("no brush given (--brush EXPR)"), std::string::npos) << r.output;
}

TEST(CliExplore, BadRateIsAUsageError) {
    const auto r =
        explore("--signals rate --rate fast --brush 'range(rate, 0, 1)'", Stderr::Merged);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("\"fast\" is not a rate"), std::string::npos) << r.output;
}

TEST(CliRenderExplore, WritesThePanelWithTheProjectsBrushes) {
    const fs::path out = fs::path(FOVEA_EXPLORE_OUT) / "render_explore.png";
    fs::create_directories(out.parent_path());
    fs::remove(out);
    const auto r = fovea::testing::run_command(
        std::string(FOVEA_BIN) + " render " + kProject + " --log " + kLog +
            " --at 5s --panel explore --size 800x450 --out " + out.string(),
        Stderr::Merged);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("174 items on 3 axes, 3 brushes"), std::string::npos) << r.output;
    const QImage image(QString::fromStdString(out.string()));
    ASSERT_FALSE(image.isNull());
    EXPECT_EQ(image.size(), QSize(800, 450));
}

TEST(CliRenderExplore, NeedsALog) {
    const auto r = fovea::testing::run_command(
        std::string(FOVEA_BIN) + " render " + kProject + " --panel explore --out x.png",
        Stderr::Merged);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("--panel explore needs --log LOG"), std::string::npos) << r.output;
}

}  // namespace
