// `fovea decode`, `fovea convert`, `fovea sim` and `fovea check FILE.dbc` as a user runs
// them.

#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tests/support/command.h"
#include "tests/support/files.h"

namespace {

namespace fs = std::filesystem;

using Result = fovea::testing::CommandResult;

// Runs fovea; `output` is standard output, or both streams when `merge` is set.
Result fovea(const std::string& args, bool merge = false) {
    using fovea::testing::Stderr;
    return fovea::testing::run_command(std::string(FOVEA_BIN) + " " + args,
                                       merge ? Stderr::Merged : Stderr::Dropped);
}

const std::string kData = std::string(FOVEA_SOURCE_DIR) + "/tests/data/can/";
const std::string kDemoDbc = std::string(FOVEA_SOURCE_DIR) + "/models/demo/demo.dbc";

std::size_t lines(const std::string& s) {
    return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

TEST(CliDecode, FramesAreWhatPythonCanReads) {
    for (const std::string log :
         {"prettyj1939__candump.log", "pythoncan__logfile.asc", "canboat__candumpSample3.txt"}) {
        const auto r = fovea("decode --frames " + kData + "logs/" + log);
        EXPECT_EQ(r.exit_code, 0) << log;
        EXPECT_EQ(r.output, fovea::testing::read_file(kData + "expected/" + log + ".frames.csv"))
            << log;
    }
}

TEST(CliDecode, DecodesJ1939ByPgnAndReportsUnknownIdsWithLines) {
    const std::string args = "decode --dbc " + kData +
                             "dbc/csselectronics__CSS-Electronics-SAE-J1939-DEMO.dbc " + kData +
                             "logs/prettyj1939__candump.log";
    const auto r = fovea(args);
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_EQ(r.output,
              "time,bus,id,message,signal,value,unit,label\n"
              "1543509533.001145,can0,0CF00400,EEC1,EngineSpeed,649,rpm,\n");
    const auto all = fovea(args, true);
    EXPECT_NE(
        all.output.find(
            "prettyj1939__candump.log:1: warning: extended ID 0x10FDA300 matches no message in the "
            "DBC files (1 frame)"),
        std::string::npos)
        << all.output;
    EXPECT_NE(all.output.find("3 frames, 1 decoded into 1 values, 2 with unknown IDs"),
              std::string::npos)
        << all.output;
}

TEST(CliDecode, LabelsAndRepeatableDbcs) {
    const std::string log =
        fs::temp_directory_path() / ("fovea_labels_" + std::to_string(getpid()) + ".log");
    std::ofstream(log)
        << "(1.000000) can0 064#0100000000000000\n(1.500000) can0 1F0#C006E00000000000\n";
    const auto r = fovea("decode --dbc " + kData + "dbc/cantools__socialledge.dbc --dbc " + kData +
                         "dbc/cantools__motohawk.dbc " + log);
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_EQ(
        r.output,
        "time,bus,id,message,signal,value,unit,label\n"
        "1.000000,can0,064,DRIVER_HEARTBEAT,DRIVER_HEARTBEAT_cmd,1,,DRIVER_HEARTBEAT_cmd_SYNC\n"
        "1.500000,can0,1F0,ExampleMessage,Temperature,250.55,degK,\n"
        "1.500000,can0,1F0,ExampleMessage,AverageRadius,3.2,m,\n"
        "1.500000,can0,1F0,ExampleMessage,Enable,1,-,Enabled\n");
    fs::remove(log);
}

TEST(CliSim, WritesALogThatDecodesBackWithTheDemoDbc) {
    const std::string log =
        fs::temp_directory_path() / ("fovea_sim_" + std::to_string(getpid()) + ".log");
    const auto sim = fovea("sim --for 10s --out " + log, true);
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    const std::string text = fovea::testing::read_file(log);
    EXPECT_TRUE(text.starts_with("(0000000000.000000) vcan0 100#")) << text.substr(0, 80);
    const std::size_t frames = lines(text);
    EXPECT_GT(frames, 15000u);  // 10 s of 41 sensors at 10 ms to 1 s
    const auto decoded = fovea("decode --dbc " + kDemoDbc + " " + log);
    EXPECT_EQ(decoded.exit_code, 0);
    EXPECT_EQ(lines(decoded.output), frames + 1);  // one signal per frame, plus the header
    EXPECT_NE(decoded.output.find("\n0.000000,vcan0,100,EngineSpeed,engine_speed,"),
              std::string::npos);
    const auto summary = fovea("decode --dbc " + kDemoDbc + " " + log, true);
    EXPECT_NE(summary.output.find(" 0 with unknown IDs, 0 shorter and 0 longer"), std::string::npos)
        << summary.output;
    EXPECT_EQ(sim.exit_code, fovea("sim --for 10s --out " + log + ".2").exit_code);
    EXPECT_EQ(text, fovea::testing::read_file(log + ".2"));  // deterministic
    fs::remove(log);
    fs::remove(log + ".2");
}

TEST(CliCheck, ValidatesDbcFiles) {
    const auto demo = fovea("check " + kDemoDbc);
    EXPECT_EQ(demo.exit_code, 0);
    EXPECT_NE(demo.output.find("demo.dbc: ok (41 messages, 41 signals, 0 warnings)"),
              std::string::npos)
        << demo.output;
    const auto lenient = fovea("check " + kData + "dbc/cantools__bad_message_length.dbc", true);
    EXPECT_EQ(lenient.exit_code, 0);
    EXPECT_NE(
        lenient.output.find("cantools__bad_message_length.dbc:40:2: warning: signal 'Signal1'"),
        std::string::npos);
    const std::string bad =
        fs::temp_directory_path() / ("fovea_bad_" + std::to_string(getpid()) + ".dbc");
    std::ofstream(bad) << "BO_ 1 M: 8 N\n SG_ S : 0|8@1+ (1,0 [0|0] \"\" N\n";
    const auto broken = fovea("check " + bad, true);
    EXPECT_EQ(broken.exit_code, 1);
    EXPECT_NE(broken.output.find(":2:22: error: expected ')' after the offset"), std::string::npos)
        << broken.output;
    fs::remove(bad);
}

// A folder where a file belongs opens and reads as an empty file: fovea check called it a
// fine empty project, decode took an empty DBC, replay an empty log, and `model = ""` (the
// project's own folder) threw from the stream and aborted. Each is an error naming it now.
TEST(CliCheck, AFolderWhereAFileBelongsIsAnErrorNamingIt) {
    fovea::testing::TempDir dir("cli_folder");
    const std::string folder = dir.path().string();
    const std::string log = kData + "logs/canboat__candumpSample3.txt";
    const auto project = fovea("check " + folder, true);
    EXPECT_EQ(project.exit_code, 1);
    EXPECT_NE(project.output.find(folder + ": error: is a folder, not a project file"),
              std::string::npos)
        << project.output;
    const auto dbc = fovea("decode --dbc " + folder + " " + log, true);
    EXPECT_EQ(dbc.exit_code, 1);
    EXPECT_NE(dbc.output.find("is a folder, not a DBC file"), std::string::npos) << dbc.output;
    const std::string demo = std::string(FOVEA_SOURCE_DIR) + "/models/demo/demo.toml";
    const auto replay = fovea("replay " + demo + " --log " + folder + " --headless", true);
    EXPECT_EQ(replay.exit_code, 1);
    EXPECT_NE(replay.output.find("is a folder, not a log"), std::string::npos) << replay.output;
    const std::pair<const char*, const char*> files[] = {
        {"[project]\nmodel = \"\"\n", "p.toml:2:"},
        {"[project]\nbackdrop = \".\"\n", "p.toml:2:"},
        {"[[bus]]\nname = \"a\"\nkind = \"sim\"\ndbc = \"\"\n", "p.toml:4:"},
        {"[volume]\nfile = \".\"\n", "p.toml:2:"}};
    for (const auto& [text, where] : files) {
        SCOPED_TRACE(text);
        std::ofstream(dir.path() / "p.toml") << text;
        const auto checked = fovea("check " + (dir.path() / "p.toml").string(), true);
        EXPECT_EQ(checked.exit_code, 1) << checked.output;
        EXPECT_NE(checked.output.find(where), std::string::npos) << checked.output;
        EXPECT_NE(checked.output.find("is a folder, not a file"), std::string::npos)
            << checked.output;
    }
}

TEST(CliDecode, UsageErrorsExitTwo) {
    EXPECT_EQ(fovea("decode " + kData + "logs/prettyj1939__candump.log").exit_code, 2);
    EXPECT_EQ(fovea("decode --frames").exit_code, 2);
    EXPECT_EQ(fovea("sim --for 10s").exit_code, 2);
    EXPECT_EQ(fovea("decode --frames /nonexistent/x.log").exit_code, 1);
}

TEST(CliConvert, AnMdf4LogConvertedToBlfDecodesToTheSameFrames) {
    fovea::testing::TempDir dir("convert");
    const std::string in = kData + "logs/csselectronics__00000001-63BEF5CD.MF4";
    const std::string out = (dir / "trace.blf").string();
    const auto r = fovea("convert " + in + " " + out, true);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(
        r.output.find("fovea convert: 4024 frames from " + in + " (MDF4) to " + out + " (BLF)"),
        std::string::npos)
        << r.output;
    EXPECT_EQ(fovea("decode --frames " + out).output, fovea("decode --frames " + in).output);
    // BLF to candump on standard output, then back through a pipe into ASC.
    const auto piped = fovea("convert " + out + " - | " + std::string(FOVEA_BIN) + " convert - " +
                             (dir / "trace.asc").string());
    EXPECT_EQ(piped.exit_code, 0);
    EXPECT_EQ(lines(fovea("decode --frames " + (dir / "trace.asc").string()).output), 4025u);
}

TEST(CliConvert, ACutInputIsConvertedUpToTheCutAndLocated) {
    fovea::testing::TempDir dir("convert_cut");
    const std::string whole = fovea::testing::read_file(kData + "logs/pythoncan__issue_1905.blf");
    const auto cut = dir / "cut.blf";
    std::ofstream(cut, std::ios::binary) << whole.substr(0, whole.size() * 2 / 3);
    const auto r = fovea("convert " + cut.string() + " " + (dir / "out.log").string(), true);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find(cut.string() + ":144: error: the file ends inside"), std::string::npos)
        << r.output;
    EXPECT_GT(lines(fovea::testing::read_file(dir / "out.log")), 0u);
    EXPECT_EQ(fovea("convert " + cut.string() + " x --to mdf4").exit_code, 2);
    EXPECT_EQ(fovea("convert " + cut.string() + " -  --to blf").exit_code, 1);
}

// `fovea index LOG`: builds the index beside the log, finds it up to date the second
// time, rebuilds it once the log changed; a log it cannot read is a located error.
TEST(CliIndex, BuildsReusesAndRebuildsTheIndexBesideTheLog) {
    fovea::testing::TempDir dir("cli_index");
    const fs::path log = dir / "sample.log";
    fs::copy_file(kData + "logs/canboat__candumpSample3.txt", log);
    const auto built = fovea("index " + log.string(), true);
    EXPECT_EQ(built.exit_code, 0) << built.output;
    EXPECT_NE(built.output.find(log.string() + ": candump, 2368 frames, 1 entry; index built: " +
                                log.string() + ".fovea-index"),
              std::string::npos)
        << built.output;
    EXPECT_NE(fovea("index " + log.string()).output.find("index up to date"), std::string::npos);
    // (The sample's last line has no line end.)
    { std::ofstream(log, std::ios::app) << "\n(1700000099.000000) can0 123#11\n"; }
    const auto rebuilt = fovea("index " + log.string(), true);
    EXPECT_NE(rebuilt.output.find("the log changed since it was indexed"), std::string::npos)
        << rebuilt.output;
    EXPECT_NE(rebuilt.output.find("2369 frames, 1 entry; index rebuilt"), std::string::npos);
    const auto missing = fovea("index " + (dir / "none.log").string(), true);
    EXPECT_EQ(missing.exit_code, 1);
    EXPECT_NE(missing.output.find((dir / "none.log").string() +
                                  ": error: cannot read the log: No such file or directory"),
              std::string::npos)
        << missing.output;
    EXPECT_EQ(fovea("index").exit_code, 2);
}

// On a terminal `fovea index` and `fovea convert` draw a progress line on standard error
// (script(1) runs them on a pseudo-terminal); through a pipe they write none.
TEST(CliIndex, IndexAndConvertShowProgressOnATerminalOnly) {
    fovea::testing::TempDir dir("cli_progress");
    const fs::path log = dir / "sample.log";
    fs::copy_file(kData + "logs/canboat__candumpSample3.txt", log);
    const auto on_terminal = [](const std::string& args) {
        return fovea::testing::run_command("script -qec '" + std::string(FOVEA_BIN) + " " + args +
                                           "' /dev/null")
            .output;
    };
    const std::string index = on_terminal("index " + log.string());
    EXPECT_NE(index.find("\rfovea index " + log.string() + "  100%  "), std::string::npos) << index;
    EXPECT_NE(index.find(" MB/s\x1b[K"), std::string::npos) << index;
    EXPECT_NE(index.find("index built"), std::string::npos);
    const std::string convert =
        on_terminal("convert " + log.string() + " " + (dir / "out.blf").string());
    EXPECT_NE(convert.find("\rfovea convert " + log.string() + "  100%  "), std::string::npos)
        << convert;
    fs::remove(log.string() + ".fovea-index");
    for (const std::string& piped :
         {fovea("index " + log.string(), true).output,
          fovea("convert " + log.string() + " " + (dir / "out2.blf").string(), true).output}) {
        EXPECT_EQ(piped.find("MB/s"), std::string::npos) << piped;
        EXPECT_EQ(piped.find('\r'), std::string::npos) << piped;
    }
}

// A batch replay draws the same progress line, how far it has read through its CAN logs,
// on a terminal only. At 100 times real time the demo scenario's 4 minutes take over two
// seconds, so the line (drawn every 100 ms) shows whatever the machine's load.
TEST(CliReplay, BatchReplayShowsProgressOnATerminalOnly) {
    fovea::testing::TempDir dir("replay_progress");
    const std::string log = (dir / "demo.log").string();
    ASSERT_EQ(fovea("sim --out " + log).exit_code, 0);
    const std::string replay = "replay " + std::string(FOVEA_SOURCE_DIR) +
                               "/models/demo/demo.toml --headless --speed 100 --log " + log;
    const std::string on_terminal =
        fovea::testing::run_command("script -qec '" + std::string(FOVEA_BIN) + " " + replay +
                                    "' /dev/null")
            .output;
    EXPECT_NE(on_terminal.find("\rfovea replay " + log + "  "), std::string::npos) << on_terminal;
    EXPECT_NE(on_terminal.find(" MB/s"), std::string::npos) << on_terminal;
    EXPECT_NE(on_terminal.find("\x1b[K"), std::string::npos) << on_terminal;
    EXPECT_NE(on_terminal.find("replayed"), std::string::npos) << on_terminal;
    const auto piped = fovea(replay, true);
    EXPECT_EQ(piped.exit_code, 0) << piped.output;
    EXPECT_NE(piped.output.find("replayed"), std::string::npos) << piped.output;
    EXPECT_EQ(piped.output.find("MB/s"), std::string::npos) << piped.output;
    EXPECT_EQ(piped.output.find('\r'), std::string::npos) << piped.output;
}

// --bus LOGBUS=PROJECTBUS: the demo scenario recorded as a BLF (channel 1) and replayed on
// a copy of the demo project whose bus is a SocketCAN bus on another interface gives the
// golden journal only when channel 1 is mapped to that bus.
TEST(CliReplay, BusMappingPutsALogBusOnTheProjectsBus) {
    fovea::testing::TempDir dir("bus_map");
    const std::string demo_dir = std::string(FOVEA_SOURCE_DIR) + "/models/demo/";
    std::string project = fovea::testing::read_file(demo_dir + "demo.toml");
    const auto replace = [&](const std::string& from, const std::string& to) {
        const auto at = project.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        project.replace(at, from.size(), to);
    };
    replace("model = \"car.obj\"", "model = \"" + demo_dir + "car.obj\"");
    replace("kind = \"sim\"\nseed = 1\nspeed = 1.0\n",
            "kind = \"socketcan\"\ninterface = \"can7\"\ndbc = \"" + kDemoDbc + "\"\n");
    const auto toml = dir / "project.toml";
    std::ofstream(toml) << project;
    ASSERT_EQ(fovea("sim --out " + (dir / "demo.log").string()).exit_code, 0);
    const auto blf = (dir / "demo.blf").string();
    ASSERT_EQ(fovea("convert " + (dir / "demo.log").string() + " " + blf).exit_code, 0);
    const std::string replay = "replay " + toml.string() + " --headless --speed max --log " + blf;
    const auto mapped =
        fovea(replay + " --bus 1=vehicle --alarms " + (dir / "mapped.csv").string(), true);
    ASSERT_EQ(mapped.exit_code, 0) << mapped.output;
    EXPECT_NE(mapped.output.find("0 on unmapped buses"), std::string::npos) << mapped.output;
    EXPECT_EQ(fovea::testing::read_file(dir / "mapped.csv"),
              fovea::testing::read_file(std::string(FOVEA_SOURCE_DIR) +
                                        "/tests/alarms/golden/demo_journal.csv"));
    const auto unmapped = fovea(replay + " --alarms " + (dir / "unmapped.csv").string(), true);
    EXPECT_NE(unmapped.output.find("381480 on unmapped buses"), std::string::npos)
        << unmapped.output;
    const auto wrong = fovea(replay + " --bus 1=powertrain", true);
    EXPECT_EQ(wrong.exit_code, 1);
    EXPECT_NE(wrong.output.find("--bus 1=powertrain: the project has no bus 'powertrain' (its "
                                "buses: vehicle)"),
              std::string::npos)
        << wrong.output;
    EXPECT_EQ(fovea(replay + " --bus 1").exit_code, 2);
}

}  // namespace
