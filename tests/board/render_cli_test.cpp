// `fovea render` as a user runs it: the board of the simulated demo, and of a log of the
// same scenario replayed up to the same data time, lay out the same instruments at the
// same levels; bad arguments and bad logs are clear errors.

#include <gtest/gtest.h>

#include <algorithm>

#include <unistd.h>

#include <QImage>
#include <filesystem>
#include <fstream>
#include <regex>

#include "tests/support/command.h"
#include "tests/support/files.h"

namespace {

namespace fs = std::filesystem;
using fovea::testing::run_command;

const std::string kFovea = FOVEA_BIN;
const std::string kDemo = std::string(FOVEA_SOURCE_DIR) + "/models/demo/demo.toml";

// "group": name, "level": n for every instrument of a --layout file, in file order.
std::vector<std::pair<std::string, int>> levels(const std::string& json) {
    std::vector<std::pair<std::string, int>> out;
    const std::regex entry(R"re("group":\s*"([^"]+)",\s*"level":\s*(\d+))re");
    for (auto it = std::sregex_iterator(json.begin(), json.end(), entry);
         it != std::sregex_iterator(); ++it)
        out.emplace_back((*it)[1].str(), std::stoi((*it)[2].str()));
    return out;
}

class RenderCli : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        temp_ = std::make_unique<fovea::testing::TempDir>("render_cli");
        dir_ = temp_->path();
        const auto sim = run_command(kFovea + " sim --out " + (dir_ / "demo.log").string());
        ASSERT_EQ(sim.exit_code, 0) << sim.output;
    }
    static void TearDownTestSuite() { temp_.reset(); }
    static inline std::unique_ptr<fovea::testing::TempDir> temp_;
    static inline fs::path dir_;  // temp_'s
};

TEST_F(RenderCli, ALogReplayedToADataTimeLaysOutLikeTheSimulatorAtThatTime) {
    const auto sim =
        run_command(kFovea + " render " + kDemo + " --at 100s --size 1280x720 --out " +
                    (dir_ / "sim.png").string() + " --layout " + (dir_ / "sim.json").string());
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    const auto log =
        run_command(kFovea + " render " + kDemo + " --log " + (dir_ / "demo.log").string() +
                    " --at 100s --size 1280x720 --out " + (dir_ / "log.png").string() +
                    " --layout " + (dir_ / "log.json").string());
    ASSERT_EQ(log.exit_code, 0) << log.output;
    EXPECT_NE(log.output.find("at 100.000 s"), std::string::npos) << log.output;
    const auto from_sim = levels(fovea::testing::read_file(dir_ / "sim.json"));
    ASSERT_GE(from_sim.size(), 5u);
    EXPECT_EQ(levels(fovea::testing::read_file(dir_ / "log.json")), from_sim)
        << "the alarms, so the DOI, so the levels agree";
    const QImage image(QString::fromStdString((dir_ / "log.png").string()));
    EXPECT_EQ(image.size(), QSize(1280, 720));
}

TEST_F(RenderCli, WithoutAtTheLogIsRenderedAtItsEnd) {
    const auto r =
        run_command(kFovea + " render " + kDemo + " --log " + (dir_ / "demo.log").string() +
                    " --size 640x360 --out " + (dir_ / "end.png").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("at 239.999 s"), std::string::npos) << r.output;
}

// A headless machine without a login session has no XDG_RUNTIME_DIR: the render says
// what it rendered and nothing else (no Qt warning about it).
TEST_F(RenderCli, AHeadlessRenderPrintsOnlyWhatItRendered) {
    const auto r = run_command("env -u XDG_RUNTIME_DIR " + kFovea + " render " + kDemo +
                               " --at 30s --size 320x180 --out " + (dir_ / "quiet.png").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(r.output.find("QStandardPaths"), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST_F(RenderCli, AnAtBeyondTheLogSaysSoAndRendersItsEnd) {
    const auto r =
        run_command(kFovea + " render " + kDemo + " --log " + (dir_ / "demo.log").string() +
                    " --at 1h --size 640x360 --out " + (dir_ / "late.png").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("the logs end before --at"), std::string::npos) << r.output;
}

TEST_F(RenderCli, TheSignalOverviewPanelRendersFromALog) {
    const fs::path png = dir_ / "sdof.png";
    const auto r =
        run_command(kFovea + " render " + kDemo + " --log " + (dir_ / "demo.log").string() +
                    " --at 100s --panel sdof --size 1280x720 --out " + png.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("the overview of 41 signals"), std::string::npos) << r.output;
    const QImage image(QString::fromStdString(png.string()));
    ASSERT_EQ(image.size(), QSize(1280, 720));
    EXPECT_NE(image.pixel(10, 10), image.pixel(640, 400)) << "tiles were drawn";
}

// Pixels of colour (the focus style), as against the grey of context contours.
int coloured_pixels(const QImage& image) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const QRgb p = image.pixel(x, y);
            n += qBlue(p) > qRed(p) + 60;
        }
    return n;
}

TEST_F(RenderCli, TheVolumePanelShowsTheCoolantChannelsInFocusDuringTheCoolantAlarm) {
    const fs::path hot = dir_ / "volume_100s.png", cold = dir_ / "volume_30s.png";
    auto r = run_command(kFovea + " render " + kDemo + " --log " + (dir_ / "demo.log").string() +
                         " --at 100s --panel volume --size 320x240 --out " + hot.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = run_command(kFovea + " render " + kDemo + " --at 30s --panel volume --size 320x240 --out " +
                    cold.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const QImage at_100(QString::fromStdString(hot.string())),
        at_30(QString::fromStdString(cold.string()));
    ASSERT_EQ(at_100.size(), QSize(320, 240));
    EXPECT_GT(coloured_pixels(at_100), 500)
        << "coolant alarm at 100 s: the channels are an opaque cyan surface";
    EXPECT_EQ(coloured_pixels(at_30), 0) << "no alarm at 30 s: everything is grey context";
}

// docs/examples/views.toml: a 3D view "car" and a backdrop view "plant".
TEST_F(RenderCli, AViewIsRenderedByItsNameAndCheckListsTheViews) {
    const std::string views = std::string(FOVEA_SOURCE_DIR) + "/docs/examples/views.toml";
    auto r = run_command(kFovea + " render " + views + " --view plant --at 5s --size 960x540 " +
                         "--out " + (dir_ / "plant.png").string() + " --layout " +
                         (dir_ / "plant.json").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("view 'plant', 3 instruments"), std::string::npos) << r.output;
    const auto plant = levels(fovea::testing::read_file(dir_ / "plant.json"));
    ASSERT_EQ(plant.size(), 3u);
    EXPECT_EQ(plant[0].first, "coolant");
    EXPECT_EQ(plant[2].first, "pump");
    r = run_command(kFovea + " render " + views + " --at 5s --size 960x540 --out " +
                    (dir_ / "car.png").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("view 'car', 4 instruments"), std::string::npos) << "the first view";
    EXPECT_EQ(QImage(QString::fromStdString((dir_ / "car.png").string())).size(), QSize(960, 540));

    r = run_command(kFovea + " render " + views + " --view boat --out " +
                    (dir_ / "boat.png").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("views.toml: error: --view boat: the project has the views car, "
                            "plant"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "boat.png"));
    r = run_command(kFovea + " render " + kDemo + " --view car --out " +
                    (dir_ / "boat.png").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("--view car: the project has no [[view]]"), std::string::npos)
        << r.output;

    r = run_command(kFovea + " check " + views);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("  view 'car': 3D model car.obj, 4 groups\n"
                            "  view 'plant': backdrop modbus-plant.svg, 3 groups\n"),
              std::string::npos)
        << r.output;
}

TEST_F(RenderCli, BadArgumentsAndLogsAreClearErrors) {
    const std::string out = " --out " + (dir_ / "x.png").string();
    auto r = run_command(kFovea + " render " + kDemo + " --log a.log --log b.csv" + out);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("not both"), std::string::npos) << r.output;
    r = run_command(kFovea + " render " + kDemo + " --log " + (dir_ / "missing.log").string() +
                    out);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("missing.log"), std::string::npos) << r.output;
    r = run_command(kFovea + " render " + kDemo + " --at soon" + out);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    r = run_command(kFovea + " render " + kDemo + " --panel nowhere" + out);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    std::ofstream(dir_ / "bad.log") << "(0.0) vcan0 100#740C\nthis is not a candump line\n";
    r = run_command(kFovea + " render " + kDemo + " --log " + (dir_ / "bad.log").string() + out);
    EXPECT_NE(r.output.find("bad.log:2"), std::string::npos) << "located: " << r.output;
    EXPECT_EQ(r.exit_code, 1) << "the image is written, but a bad line fails the run like a replay";
    EXPECT_TRUE(fs::exists(dir_ / "x.png"));
}

}  // namespace
