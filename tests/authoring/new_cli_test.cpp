// `fovea new` as a user runs it: on every DBC in tests/data, with and without a log of
// the bus, the project it writes passes `fovea check` and renders with no two
// instruments overlapping (render --layout); bad input writes nothing.

#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "tests/support/command.h"
#include "tests/support/files.h"

namespace {

namespace fs = std::filesystem;

using Result = fovea::testing::CommandResult;

const fs::path kCan = fs::path(FOVEA_SOURCE_DIR) / "tests/data/can";

Result fovea(const std::string& args) {
    return fovea::testing::run_command(std::string(FOVEA_BIN) + " " + args);
}

std::string quoted(const fs::path& p) {
    return "'" + p.string() + "'";
}

struct Rect {
    double x, y, w, h;
};

std::vector<Rect> rectangles(const fs::path& layout) {
    const std::string text = fovea::testing::read_file(layout);
    const QJsonDocument doc = QJsonDocument::fromJson(QByteArray::fromStdString(text));
    std::vector<Rect> out;
    for (const auto& item : doc.object()["instruments"].toArray()) {
        const QJsonArray r = item.toObject()["rect"].toArray();
        out.push_back({r[0].toDouble(), r[1].toDouble(), r[2].toDouble(), r[3].toDouble()});
    }
    return out;
}

// Pairs of instruments whose rectangles share more than half a pixel each way.
int overlaps(const std::vector<Rect>& rects) {
    int n = 0;
    for (std::size_t a = 0; a < rects.size(); ++a)
        for (std::size_t b = a + 1; b < rects.size(); ++b) {
            const Rect &p = rects[a], &q = rects[b];
            if (p.w <= 0 || q.w <= 0) continue;
            if (p.x < q.x + q.w - 0.5 && q.x < p.x + p.w - 0.5 && p.y < q.y + q.h - 0.5 &&
                q.y < p.y + p.h - 0.5)
                ++n;
        }
    return n;
}

class NewCommand : public ::testing::Test {
  protected:
    // fovea new, check and render --layout on what it wrote; `extra` goes to new,
    // `render_extra` to render.
    void new_check_render(const std::string& name, const std::string& extra,
                          const std::string& render_extra = "") {
        const fs::path out = dir_.path() / (name + ".toml");
        const Result made = fovea("new " + quoted(out) + " " + extra);
        ASSERT_EQ(made.exit_code, 0) << name << ": " << made.output;
        EXPECT_NE(made.output.find("wrote"), std::string::npos) << made.output;
        const Result checked = fovea("check " + quoted(out));
        EXPECT_EQ(checked.exit_code, 0) << name << ": " << checked.output;
        const fs::path json = dir_.path() / (name + ".json");
        const Result rendered =
            fovea("render " + quoted(out) + " " + render_extra + " --out " +
                  quoted(dir_.path() / (name + ".png")) + " --layout " + quoted(json));
        ASSERT_EQ(rendered.exit_code, 0) << name << ": " << rendered.output;
        const auto rects = rectangles(json);
        EXPECT_FALSE(rects.empty()) << name;
        EXPECT_EQ(overlaps(rects), 0) << name << ": " << rects.size() << " instruments";
    }

    fovea::testing::TempDir dir_{"new_cli"};
};

TEST_F(NewCommand, EveryDbcInTestDataGivesAProjectThatChecksAndRendersWithoutOverlaps) {
    std::set<std::string> refused;
    int made = 0;
    for (const auto& entry : fs::directory_iterator(kCan / "dbc")) {
        const std::string name = entry.path().stem().string();
        const fs::path out = dir_.path() / (name + ".toml");
        const Result r = fovea("new " + quoted(out) + " --dbc " + quoted(entry.path()));
        if (r.exit_code != 0) {
            // Two files of tests/data hold no message at all (a comment encoding test,
            // an attribute test): refused, nothing written.
            EXPECT_EQ(r.exit_code, 1) << r.output;
            EXPECT_NE(r.output.find("defines no message"), std::string::npos) << r.output;
            EXPECT_FALSE(fs::exists(out)) << name;
            refused.insert(name);
            continue;
        }
        fs::remove(out);
        new_check_render(name, "--dbc " + quoted(entry.path()));
        ++made;
    }
    EXPECT_EQ(refused, (std::set<std::string>{"cantools__cp1252", "cantools__issue_199"}));
    EXPECT_EQ(made, 27);
}

TEST_F(NewCommand, ALogKeepsTheMessagesItHoldsWithTheirPeriodsAndStaleAlarms) {
    const fs::path dbc = kCan / "dbc/canboat__canboat.dbc";
    const fs::path log = kCan / "logs/canboat__candumpSample3.txt";
    new_check_render("boat", "--dbc " + quoted(dbc) + " --j1939 --log " + quoted(log),
                     "--log " + quoted(log));
    const std::string text = fovea::testing::read_file(dir_.path() / "boat.toml");
    // 23 of the DBC's 345 messages occur in the log; each is a group.
    std::size_t groups = 0;
    for (std::size_t at = text.find("[[group]]"); at != std::string::npos;
         at = text.find("[[group]]", at + 1))
        ++groups;
    EXPECT_EQ(groups, 23u);
    EXPECT_NE(text.find("kind = \"stale\""), std::string::npos);
    EXPECT_NE(text.find("priority = \"low\""), std::string::npos);
    EXPECT_NE(text.find("(observed)"), std::string::npos);
    EXPECT_NE(text.find("the DBC gives no range"), std::string::npos);
    EXPECT_NE(text.find("period = "), std::string::npos);
    // Replayed, the log the project was made from raises no alarm: no period was taken
    // from a burst or from a message that stops.
    const Result replayed = fovea("replay " + quoted(dir_.path() / "boat.toml") + " --log " +
                                  quoted(log) + " --headless --speed max");
    EXPECT_EQ(replayed.exit_code, 0) << replayed.output;
    EXPECT_NE(replayed.output.find("0 annunciated"), std::string::npos) << replayed.output;
    // The interface the log names, so that the project replays it.
    EXPECT_NE(text.find("interface = \"slcan0\""), std::string::npos) << text.substr(0, 600);
}

TEST_F(NewCommand, OtherLogsOfTestData) {
    const std::pair<const char*, const char*> pairs[] = {
        {"csselectronics__CSS-Electronics-SAE-J1939-DEMO.dbc", "prettyj1939__candump.log"},
        {"opendbc__honda_civic_hatchback_ex_2017_can_generated.dbc", "pythoncan__issue_1299.asc"},
        {"cantools__multiplex_2.dbc", "pythoncan__single_frame.asc"},
        {"opendbc__ford_lincoln_base_pt.dbc", "pythoncan__test_CanFdMessage.asc"},
    };
    int n = 0;
    for (const auto& [dbc, log] : pairs)
        new_check_render("pair" + std::to_string(n++), "--j1939 --dbc " +
                                                           quoted(kCan / "dbc" / dbc) + " --log " +
                                                           quoted(kCan / "logs" / log));
}

TEST_F(NewCommand, ADbcThatDoesNotParseWritesNothingAndSaysWhere) {
    const fs::path dbc = dir_.path() / "broken.dbc";
    std::ofstream(dbc) << "VERSION \"\"\n\nBO_ 100 Engine: 8 ECU\n SG_ Speed : 0|16@1+ (0.1,0) "
                          "[0|250] \"km/h\" Vector__XXX\n SG_ Torque 16|1x@1+ (1,0) [0|1]\n";
    const fs::path out = dir_.path() / "broken.toml";
    const Result r = fovea("new " + quoted(out) + " --dbc " + quoted(dbc));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("broken.dbc:5:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("nothing written"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(NewCommand, ALogOfAnotherBusWritesNothingAndSaysWhatItHolds) {
    const fs::path out = dir_.path() / "other.toml";
    const Result r =
        fovea("new " + quoted(out) + " --dbc " + quoted(kCan / "dbc/cantools__motohawk.dbc") +
              " --log " + quoted(kCan / "logs/canboat__candumpSample3.txt"));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("canboat__candumpSample3.txt: error: the logs hold 2368 frames, none "
                            "of them a message of cantools__motohawk.dbc"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(NewCommand, AnExistingFileIsKeptWithoutForce) {
    const fs::path out = dir_.path() / "mine.toml";
    std::ofstream(out) << "# mine\n";
    const std::string dbc = " --dbc " + quoted(kCan / "dbc/cantools__motohawk.dbc");
    const Result refused = fovea("new " + quoted(out) + dbc);
    EXPECT_EQ(refused.exit_code, 1) << refused.output;
    EXPECT_NE(refused.output.find("--force overwrites it"), std::string::npos) << refused.output;
    EXPECT_EQ(fovea::testing::read_file(out), "# mine\n");
    const Result forced = fovea("new " + quoted(out) + dbc + " --force");
    EXPECT_EQ(forced.exit_code, 0) << forced.output;
    EXPECT_NE(fovea::testing::read_file(out).find("[[group]]"), std::string::npos);
}

// No project at all: render and replay build the project of `fovea new` in memory.
TEST_F(NewCommand, RenderAndReplayWithoutAProjectShowWhatNewWouldWrite) {
    const fs::path dbc = kCan / "dbc/canboat__canboat.dbc";
    const fs::path log = kCan / "logs/canboat__candumpSample3.txt";
    const std::string source = " --dbc " + quoted(dbc) + " --j1939 --log " + quoted(log);
    new_check_render("written", source, "--log " + quoted(log) + " --at 8s");
    const fs::path json = dir_.path() / "memory.json";
    const Result rendered = fovea("render" + source + " --at 8s --out " +
                                  quoted(dir_.path() / "memory.png") + " --layout " + quoted(json));
    ASSERT_EQ(rendered.exit_code, 0) << rendered.output;
    EXPECT_EQ(fovea::testing::read_file(json),
              fovea::testing::read_file(dir_.path() / "written.json"));
    const Result replayed = fovea("replay" + source + " --headless --speed max");
    EXPECT_EQ(replayed.exit_code, 0) << replayed.output;
    EXPECT_NE(replayed.output.find("replayed 2368 frames"), std::string::npos) << replayed.output;
    // The log may also come as the first argument, as after a PROJECT.
    const Result positional = fovea("replay --dbc " + quoted(dbc) + " --j1939 " + quoted(log) +
                                    " --headless --speed max");
    EXPECT_EQ(positional.exit_code, 0) << positional.output;
    // A PROJECT and --dbc, or neither: usage errors.
    const Result both = fovea("render " + quoted(dir_.path() / "written.toml") + source +
                              " --out " + quoted(dir_.path() / "x.png"));
    EXPECT_EQ(both.exit_code, 2) << both.output;
    EXPECT_NE(both.output.find("give a PROJECT or --dbc (a project made in memory), not both"),
              std::string::npos)
        << both.output;
    const Result neither = fovea("replay --log " + quoted(log) + " --headless");
    EXPECT_EQ(neither.exit_code, 2) << neither.output;
    EXPECT_NE(neither.output.find("fovea replay: PROJECT is required (or --dbc"), std::string::npos)
        << neither.output;
    // Bad input is said as by `fovea new`.
    const Result unmatched =
        fovea("render --dbc " + quoted(kCan / "dbc/cantools__motohawk.dbc") + " --log " +
              quoted(log) + " --out " + quoted(dir_.path() / "y.png"));
    EXPECT_EQ(unmatched.exit_code, 1) << unmatched.output;
    EXPECT_NE(unmatched.output.find("none of them a message of cantools__motohawk.dbc"),
              std::string::npos)
        << unmatched.output;
    EXPECT_FALSE(fs::exists(dir_.path() / "y.png"));
}

// With a 3D model the anchors lie on its top, [x, y, z] in its coordinates.
TEST_F(NewCommand, AModelGetsAnchorsOnItsTop) {
    const fs::path demo = fs::path(FOVEA_SOURCE_DIR) / "models/demo";
    new_check_render("car",
                     "--dbc " + quoted(demo / "demo.dbc") + " --model " + quoted(demo / "car.obj"));
    const std::string text = fovea::testing::read_file(dir_.path() / "car.toml");
    EXPECT_NE(text.find("model = "), std::string::npos);
    EXPECT_NE(text.find("on the top of the 3D model"), std::string::npos);
    const Result missing =
        fovea("new " + quoted(dir_.path() / "none.toml") + " --dbc " + quoted(demo / "demo.dbc") +
              " --model " + quoted(dir_.path() / "none.obj"));
    EXPECT_EQ(missing.exit_code, 1) << missing.output;
    EXPECT_NE(missing.output.find("none.obj"), std::string::npos) << missing.output;
    EXPECT_FALSE(fs::exists(dir_.path() / "none.toml"));
}

// With a backdrop the anchors lie on a grid over the picture, [x, y] in its pixels.
TEST_F(NewCommand, ABackdropGetsAnchorsOverThePicture) {
    const fs::path svg = fs::path(FOVEA_SOURCE_DIR) / "tests/data/backdrop/plant.svg";
    new_check_render("plant", "--dbc " + quoted(kCan / "dbc/cantools__motohawk.dbc") +
                                  " --backdrop " + quoted(svg));
    const std::string text = fovea::testing::read_file(dir_.path() / "plant.toml");
    EXPECT_NE(text.find("backdrop = \""), std::string::npos) << text;
    EXPECT_NE(text.find("in the backdrop's pixels"), std::string::npos) << text;
    const std::regex position(R"(position = \[([-0-9.e]+), ([-0-9.e]+)\])");
    int anchors = 0;
    for (std::sregex_iterator m(text.begin(), text.end(), position), end; m != end; ++m) {
        const double x = std::stod((*m)[1]), y = std::stod((*m)[2]);
        EXPECT_TRUE(x > 0 && x < 640 && y > 0 && y < 400) << m->str();
        ++anchors;
    }
    EXPECT_GT(anchors, 0) << text;
}

TEST_F(NewCommand, ABackdropThatDoesNotLoadWritesNothingAndSaysWhich) {
    const fs::path broken = dir_.path() / "broken.svg";
    std::ofstream(broken) << "<svg xmlns=\"http://www.w3.org/2000/svg\"><rect";
    const fs::path out = dir_.path() / "broken.toml";
    const Result r =
        fovea("new " + quoted(out) + " --dbc " + quoted(kCan / "dbc/cantools__motohawk.dbc") +
              " --backdrop " + quoted(broken));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("the backdrop '" + broken.string() + "' does not load"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(out));
    const Result both =
        fovea("new " + quoted(out) + " --dbc " + quoted(kCan / "dbc/cantools__motohawk.dbc") +
              " --backdrop " + quoted(broken) + " --model " + quoted(broken));
    EXPECT_NE(both.exit_code, 0) << both.output;
    EXPECT_NE(both.output.find("excludes"), std::string::npos) << both.output;
    EXPECT_FALSE(fs::exists(out));
}

// `fovea check` loads the backdrop as the window would, and says where it was named.
TEST_F(NewCommand, CheckReportsABackdropThatDoesNotLoadAtItsKey) {
    std::ofstream(dir_.path() / "broken.svg") << "<svg xmlns=\"http://www.w3.org/2000/svg\"><rect";
    const fs::path project = dir_.path() / "p.toml";
    std::ofstream(project) << "[project]\nname = \"p\"\nbackdrop = \"broken.svg\"\n";
    const Result r = fovea("check " + quoted(project));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find(project.string() + ":3:12: error: the backdrop '"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("broken.svg' does not load"), std::string::npos) << r.output;
}

TEST_F(NewCommand, OptionsReachTheBus) {
    const fs::path out = dir_.path() / "fd.toml";
    const Result r =
        fovea("new " + quoted(out) + " --dbc " + quoted(kCan / "dbc/cantools__motohawk.dbc") +
              " --interface vcan3 --fd --j1939");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string text = fovea::testing::read_file(out);
    EXPECT_NE(text.find("interface = \"vcan3\""), std::string::npos) << text;
    EXPECT_NE(text.find("fd = true"), std::string::npos) << text;
    EXPECT_NE(text.find("j1939 = true"), std::string::npos) << text;
    EXPECT_EQ(fovea("check " + quoted(out)).exit_code, 0);
}

}  // namespace
