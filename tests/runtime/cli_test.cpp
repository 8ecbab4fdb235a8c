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

// Every command's help comes from its declaration: usage line, options, exit codes.
TEST(Cli, EveryCommandHasHelpFromItsDeclaration) {
    const auto top = fovea("--help");
    for (const std::string command : {"open", "new", "check", "run", "decode", "convert", "sim",
                                      "volume", "render", "replay", "edge", "explore"}) {
        EXPECT_NE(top.output.find("\n  " + command + " "), std::string::npos)
            << command << " is listed:\n"
            << top.output;
        const auto help = fovea(command + " --help");
        EXPECT_EQ(help.exit_code, 0) << command;
        EXPECT_NE(help.output.find("usage: fovea " + command), std::string::npos) << help.output;
        EXPECT_NE(help.output.find("2  usage errors"), std::string::npos) << help.output;
    }
    EXPECT_EQ(fovea("help").output, top.output);
    const auto render = fovea("render --help");
    EXPECT_NE(render.output.find("--timeout DURATION"), std::string::npos) << render.output;
    EXPECT_NE(render.output.find("--size WxH=1920x1080"), std::string::npos) << render.output;
    EXPECT_NE(render.output.find("T of wall time"), std::string::npos) << render.output;
}

// Usage errors name the option and say what it takes; all exit with 2.
TEST(Cli, UsageErrorsNameTheOption) {
    const std::string out = " --out " + (fs::temp_directory_path() / "never.png").string();
    const std::pair<std::string, std::string> cases[] = {
        {"render " + kDemo + " --size 10x10" + out,
         "fovea render: --size must be WIDTHxHEIGHT, each 64..16384"},
        {"render " + kDemo + " --at=soon" + out,
         "fovea render: --at \"soon\" is not a duration (try 75s)"},
        {"render " + kDemo + " --dpr 9" + out, "fovea render: --dpr must be between 1 and 4"},
        {"render " + kDemo + " --timeout 0s" + out, "--timeout \"0s\" is not a duration"},
        {"sim --for 0s" + out, "fovea sim: --for \"0s\" is not a duration (try 180s, 10min)"},
        {"sim --seed -1" + out, "fovea sim: --seed \"-1\" is not a whole number"},
        {"replay " + kDemo + " --log x.log --speed 0",
         "--speed \"0\" must be a factor in (0, 1000]"},
        {"volume phantom:16 --size 0x4" + out,
         "fovea volume: --size must be WIDTHxHEIGHT, as in 512x512"},
        {"volume phantom:16 --threads 0" + out, "--threads must be a number from 1 to 256"},
        {"volume phantom:16 --threshold 1,warm" + out, "--threshold 'warm' is not a number"},
        {"run --headless " + kDemo + " --for", "fovea run: --for needs a value"},
        {"run --headless " + kDemo + " --bogus=1", "fovea run: unknown option --bogus=1"},
        {"run --headless " + kDemo + " " + kDemo, "unexpected argument"},
        {"frobnicate", "fovea: unknown command 'frobnicate'"},
        {"open", "fovea open: PROJECT is required"},
        {"edge " + kDemo + " --group g --node n", "fovea edge: --broker is required"},
        {"edge " + kDemo + " --broker http://x --group g --node n",
         "fovea edge: --broker: 'http://x' is not a broker URL"},
        {"edge " + kDemo + " --broker mqtt://127.0.0.1:1 --group g --node n --keepalive 2s",
         "fovea edge: --keepalive is whole seconds from 5s to 65535s"},
    };
    for (const auto& [args, message] : cases) {
        const auto r = fovea(args);
        EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
        EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
        EXPECT_NE(r.output.find("usage: fovea"), std::string::npos) << r.output;
    }
}

// --log takes one value each time: the project after it is the project, not a log.
TEST(Cli, AListOptionTakesOneValuePerOccurrence) {
    const fs::path log =
        fs::temp_directory_path() / ("fovea_cli_" + std::to_string(getpid()) + ".log");
    ASSERT_EQ(fovea("sim --for 2s --out " + log.string()).exit_code, 0);
    const auto r = fovea("replay --log " + log.string() + " --log " + log.string() + " " + kDemo +
                         " --headless --speed max");
    fs::remove(log);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("fovea: replayed "), std::string::npos) << r.output;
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
