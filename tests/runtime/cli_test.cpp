// The `fovea` executable as a user runs it: exit codes, messages, files written.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tests/support/command.h"
#include "tests/support/files.h"

namespace {

namespace fs = std::filesystem;

using Result = fovea::testing::CommandResult;

Result fovea(const std::string& args) {
    return fovea::testing::run_command(std::string(FOVEA_BIN) + " " + args);
}

const std::string kDemo = std::string(FOVEA_SOURCE_DIR) + "/models/demo/demo.toml";

TEST(Cli, VersionAndHelpExitZero) {
    EXPECT_EQ(fovea("--version").exit_code, 0);
    const auto help = fovea("--help");
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_NE(help.output.find("check FILE"), std::string::npos);
    EXPECT_EQ(fovea("run --help").exit_code, 0);
}

TEST(Cli, UsageErrorsExitTwo) {
    EXPECT_EQ(fovea("frobnicate").exit_code, 2);
    EXPECT_EQ(fovea("check").exit_code, 2);
    const auto r = fovea("run --headless " + kDemo + " --for ten");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("--for \"ten\" is not a duration"), std::string::npos) << r.output;
    EXPECT_EQ(fovea("run --headless --bogus " + kDemo).exit_code, 2);
}

TEST(Cli, CheckAcceptsTheDemoProject) {
    const auto r = fovea("check " + kDemo);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("ok (41 signals"), std::string::npos) << r.output;
}

TEST(Cli, CheckNamesLineAndColumnOfEveryError) {
    const fs::path file =
        fs::temp_directory_path() / ("fovea_cli_" + std::to_string(getpid()) + ".toml");
    std::ofstream(file) << "[project]\nname = \"x\"\nspeling = 1\n\n[[bus]]\nname = \"b\"\nkind = "
                           "\"sim\"\nseed = \"one\"\n";
    const auto r = fovea("check " + file.string());
    fs::remove(file);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find(file.string() + ":3:1: error: unknown key 'speling' in [project]"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find(file.string() +
                            ":8:8: error: 'seed' in [[bus]] 'b' must be an integer, not a string"),
              std::string::npos)
        << r.output;
}

TEST(Cli, CheckOfAMissingFileExitsOne) {
    const auto r = fovea("check /nonexistent/p.toml");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("/nonexistent/p.toml: error: no such file"), std::string::npos);
}

TEST(Cli, RunWritesTheSameSamplesTwice) {
    const fs::path a = fs::temp_directory_path() / ("fovea_a_" + std::to_string(getpid()) + ".csv");
    const fs::path b = fs::temp_directory_path() / ("fovea_b_" + std::to_string(getpid()) + ".csv");
    const auto ra =
        fovea("run --headless " + kDemo + " --speed max --for 30s --samples " + a.string());
    const auto rb =
        fovea("run --headless " + kDemo + " --speed max --for 30s --samples " + b.string());
    ASSERT_EQ(ra.exit_code, 0) << ra.output;
    ASSERT_EQ(rb.exit_code, 0) << rb.output;
    const std::string text = fovea::testing::read_file(a);
    EXPECT_EQ(text, fovea::testing::read_file(b));
    EXPECT_TRUE(text.starts_with("time,signal,value,unit,quality\n0.000000,engine_speed,"))
        << text.substr(0, 200);
    // 30 s of 41 signals at their cycle times.
    EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 45000);
    EXPECT_NE(ra.output.find("queue dropped 0"), std::string::npos) << ra.output;
    fs::remove(a);
    fs::remove(b);
}

}  // namespace
