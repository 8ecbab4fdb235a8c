// Boards generated for projects without [[group]] (runtime/authoring/generated_board.h,
// sample_log_project.h): one group per CAN message with data, per Modbus poll group and
// per signal-name prefix of a sample log, their levels, one anchor each on a grid, and
// a project with groups left exactly as loaded.

#include "runtime/authoring/generated_board.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "runtime/authoring/sample_log_project.h"
#include "runtime/project_writer.h"
#include "runtime/session.h"
#include "tests/support/files.h"

namespace fovea::runtime::authoring {
namespace {

namespace fs = std::filesystem;
using Names = std::vector<std::string>;

const fs::path kSource = FOVEA_SOURCE_DIR;

class GeneratedBoard : public ::testing::Test {
  protected:
    fs::path write(const std::string& name, const std::string& text) {
        const fs::path file = dir_ / name;
        std::ofstream(file, std::ios::binary) << text;
        return file;
    }
    Project load(const fs::path& file) {
        auto p = load_project(file);
        EXPECT_TRUE(p) << p.error().str();
        return p ? *p : Project{};
    }
    fovea::testing::TempDir dir_{"generated_board"};
};

const models::display::GroupConfig* find_group(const Project& p, const std::string& caption) {
    for (const auto& g : p.groups)
        if (g.caption == caption) return &g;
    return nullptr;
}

// Every group anchored at an anchor of its own name, all at distinct points.
void expect_anchored_apart(const Project& p) {
    std::set<std::pair<float, float>> points;
    for (const auto& g : p.groups) {
        EXPECT_EQ(g.anchor, g.name);
        const auto at = models::scene::find_anchor(p.anchors, g.anchor);
        ASSERT_TRUE(at) << g.name;
        EXPECT_TRUE(points.insert({at->x, at->y}).second) << g.name;
    }
}

constexpr const char* kPlant = R"(
[project]
name = "plant"

[[device]]
name = "plant"
kind = "modbus-tcp"
host = "127.0.0.1"
port = 1502

[[device.poll]]
name = "process"
period = "200ms"
[[device.poll.register]]
signal = "tank_level"
table = "holding"
address = 0
unit = "%"
description = "Tank level"
[[device.poll.register]]
signal = "outlet_flow"
table = "input"
address = 0
type = "float32"
unit = "m3/h"

[[device.poll]]
name = "states"
period = "1s"
[[device.poll.register]]
signal = "pump"
count = 2
table = "coil"
address = 0
type = "bool"
[[device.poll.register]]
signal = "valve_open"
table = "discrete"
address = 0
type = "bool"

[[device.poll]]
name = "mode"
period = "1s"
[[device.poll.register]]
signal = "pump_mode"
table = "holding"
address = 5
enum = { 0 = "off", 1 = "auto", 2 = "manual" }

[[device]]
name = "meter"
kind = "modbus-tcp"
host = "127.0.0.1"
port = 1503
[[device.poll]]
name = "energy"
period = "1s"
[[device.poll.register]]
signal = "power"
table = "input"
address = 0
unit = "kW"
)";

TEST_F(GeneratedBoard, OneGroupPerModbusPollGroupWithLevelsFromTheRegisterMap) {
    Project p = load(write("plant.toml", kPlant));
    ASSERT_TRUE(p.groups.empty());
    auto done = complete_board(p);
    ASSERT_TRUE(done) << done.error().str();
    EXPECT_TRUE(p.board_generated);
    ASSERT_EQ(p.groups.size(), 4u);
    EXPECT_EQ(p.anchors.size(), 4u);

    const auto* process = find_group(p, "plant.process");
    ASSERT_NE(process, nullptr);
    EXPECT_EQ(process->name, "plant_process");
    EXPECT_EQ(process->signals, (Names{"tank_level", "outlet_flow"}));
    EXPECT_EQ(process->labels, (Names{"Tank level", "outlet_flow"}));  // the description
    // Two numeric signals of different units: numerics, then a trace.
    EXPECT_EQ(process->levels, (Names{"led", "numerics", "trace"}));

    // Coils and discrete inputs are two-state: LEDs.
    const auto* states = find_group(p, "plant.states");
    ASSERT_NE(states, nullptr);
    EXPECT_EQ(states->signals, (Names{"pump0", "pump1", "valve_open"}));
    EXPECT_EQ(states->levels.front(), "led");
    for (const auto& level : states->levels) EXPECT_NE(level, "bar") << level;

    // An enumeration is text.
    const auto* mode = find_group(p, "plant.mode");
    ASSERT_NE(mode, nullptr);
    EXPECT_NE(std::find(mode->levels.begin(), mode->levels.end(), "text"), mode->levels.end());

    const auto* energy = find_group(p, "meter.energy");
    ASSERT_NE(energy, nullptr);
    EXPECT_EQ(energy->levels, (Names{"led", "numeric", "bar"}));
    expect_anchored_apart(p);
    for (const auto& a : p.anchors) EXPECT_TRUE(a.planar);
    // What the window would open: the session accepts it.
    EXPECT_TRUE(Session::create(p, {.sources_from_logs = true}));
}

TEST_F(GeneratedBoard, TheModbusExampleOfIssue25OpensOnOneGroup) {
    auto session = Session::open(kSource / "tests/data/projects/modbus-loopback.toml",
                                 {.sources_from_logs = true});
    ASSERT_TRUE(session) << session.error().str();
    const Project& p = (*session)->project();
    EXPECT_TRUE(p.board_generated);
    ASSERT_EQ(p.groups.size(), 1u);
    EXPECT_EQ(p.groups[0].caption, "loopback.fast");
    EXPECT_EQ(p.groups[0].signals.size(), 13u);  // hr0..hr9, hf, ir0, coil0
    EXPECT_EQ(p.groups[0].signals.back(), "coil0");
}

TEST_F(GeneratedBoard, OneGroupPerCanMessageThatCarriesData) {
    auto session =
        Session::open(kSource / "tests/data/projects/vcan.toml", {.sources_from_logs = true});
    ASSERT_TRUE(session) << session.error().str();
    const Project& p = (*session)->project();
    EXPECT_TRUE(p.board_generated);
    // The demo DBC's 41 messages, each with data; the same groups as `fovea new` would write.
    EXPECT_EQ(p.groups.size(), 41u);
    for (const auto& g : p.groups) {
        EXPECT_FALSE(g.signals.empty()) << g.name;
        EXPECT_FALSE(g.levels.empty()) << g.name;
        EXPECT_EQ(g.levels.front(), "led") << g.name;
    }
    expect_anchored_apart(p);
}

TEST_F(GeneratedBoard, AProjectWithGroupsIsNeverChanged) {
    const fs::path demo = kSource / "models/demo/demo.toml";
    const Project loaded = load(demo);
    ASSERT_FALSE(loaded.groups.empty());
    Project completed = loaded;
    ASSERT_TRUE(complete_board(completed));
    EXPECT_EQ(completed, loaded);
    EXPECT_FALSE(completed.board_generated);
    auto session = Session::open(demo, {.sources_from_logs = true});
    ASSERT_TRUE(session) << session.error().str();
    EXPECT_EQ((*session)->project(), loaded);
}

TEST_F(GeneratedBoard, NothingToShowLeavesTheProjectAlone) {
    const fs::path file = write("empty.toml", "[project]\nname = \"nothing\"\n");
    Project p = load(file);
    ASSERT_TRUE(complete_board(p));
    EXPECT_TRUE(p.groups.empty());
    EXPECT_FALSE(p.board_generated);
}

TEST_F(GeneratedBoard, GroupNamesAvoidTheFilesOwnAnchors) {
    std::string text = kPlant;
    text += "\n[[anchor]]\nname = \"plant_process\"\nposition = [10, 10]\n";
    Project p = load(write("anchored.toml", text));
    ASSERT_TRUE(complete_board(p));
    ASSERT_EQ(p.anchors.size(), 5u);
    EXPECT_EQ(find_group(p, "plant.process")->name, "plant_process_2");
    EXPECT_TRUE(Session::create(p, {.sources_from_logs = true}));
}

TEST(SamplePrefix, DotsBeforeTheLastUnderscoresBeforeTheFirst) {
    EXPECT_EQ(signal_prefix("EngineData.EngineSpeed"), "EngineData");
    EXPECT_EQ(signal_prefix("vcan.EngineData.EngineSpeed"), "vcan.EngineData");
    EXPECT_EQ(signal_prefix("wheel_speed_fl"), "wheel");
    EXPECT_EQ(signal_prefix("gear"), "");
    EXPECT_EQ(signal_prefix("_hidden"), "");
    EXPECT_EQ(signal_prefix("trailing_"), "");
}

TEST_F(GeneratedBoard, ASampleLogGivesItsSignalsAndAGroupPerPrefix) {
    const fs::path log = write("samples.csv",
                               "time,signal,value,unit,quality\n"
                               "0.000000,wheel_speed_fl,12.5,km/h,good\n"
                               "0.000000,wheel_speed_fr,12.25,km/h,good\n"
                               "0.005000,wheel_speed_fr,nan,km/h,bad/no_communication\n"
                               "0.010000,door_open,1,,good\n"
                               "0.020000,door_open,0,,uncertain/stale\n"
                               "0.020000,gear,3,,good\n"
                               "0.030000,\"odd, name\",1.5,V,bad/no_communication\n"
                               "not a row\n");
    auto made = project_from_sample_logs({log}, dir_ / "samples.toml");
    ASSERT_TRUE(made) << made.error().str();
    const Project& p = *made;
    EXPECT_EQ(p.name, "samples");
    EXPECT_TRUE(p.board_generated);
    // "odd, name" cannot be a project's signal: the replay reports its rows.
    ASSERT_EQ(p.signals.size(), 4u);
    EXPECT_EQ(p.signals[2].name, "wheel_speed_fl");
    EXPECT_EQ(p.signals[2].unit, "km/h");
    EXPECT_EQ(p.signals[3].name, "wheel_speed_fr");
    EXPECT_EQ(p.signals[3].max, 12.25);  // the NaN of a Bad sample is no value
    ASSERT_EQ(p.groups.size(), 3u);      // door, wheel, and "signals" for the names without
    const auto* wheel = find_group(p, "wheel");
    ASSERT_NE(wheel, nullptr);
    EXPECT_EQ(wheel->labels, (Names{"speed_fl", "speed_fr"}));
    EXPECT_EQ(wheel->levels, (Names{"led", "numeric", "multibar", "bars"}));
    const auto* door = find_group(p, "door");
    ASSERT_NE(door, nullptr);
    EXPECT_EQ(door->levels.front(), "led");  // only ever 0 or 1: two-state
    const auto* rest = find_group(p, "signals");
    ASSERT_NE(rest, nullptr);
    EXPECT_EQ(rest->signals, (Names{"gear"}));
    expect_anchored_apart(p);
    // It replays: the session knows every signal, and the writer keeps it.
    EXPECT_TRUE(Session::create(p, {.sources_from_logs = true}));
    const fs::path saved = dir_ / "samples.toml";
    ASSERT_TRUE(save_project(p, saved));
    Project again = load(saved);
    again.board_generated = true;
    EXPECT_EQ(again, p);
}

TEST_F(GeneratedBoard, AFileThatIsNotASampleLogIsALocatedError) {
    const fs::path log = write("wrong.csv", "a,b,c\n1,2,3\n");
    auto made = project_from_sample_logs({log}, dir_ / "wrong.toml");
    ASSERT_FALSE(made);
    EXPECT_NE(made.error().str().find("wrong.csv:1:1: error: not a Fovea sample log"),
              std::string::npos)
        << made.error().str();
    const fs::path empty = write("empty.csv", "time,signal,value,unit,quality\n");
    auto none = project_from_sample_logs({empty}, dir_ / "empty.toml");
    ASSERT_FALSE(none);
    EXPECT_NE(none.error().str().find("holds no sample"), std::string::npos);
}

}  // namespace
}  // namespace fovea::runtime::authoring
