// Generated boards as a user meets them (issue #25): the bundled examples as they were
// without [[group]] (copies in tests/data/projects), rendered with `fovea render --layout`
// against a real peer or a log, and a sample log that `fovea run --samples` wrote,
// replayed and rendered without a project; `fovea new --from` keeps the file's text and
// appends the board it opens on.

#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <filesystem>
#include <fstream>
#include <map>

#include "tests/modbus/peer_process.h"
#include "tests/support/command.h"
#include "tests/support/files.h"

namespace {

namespace fs = std::filesystem;

using Result = fovea::testing::CommandResult;

const fs::path kSource = FOVEA_SOURCE_DIR;
const fs::path kProjects = kSource / "tests/data/projects";

Result fovea(const std::string& args) {
    return fovea::testing::run_command(std::string(FOVEA_BIN) + " " + args);
}

std::string quoted(const fs::path& p) {
    return "'" + p.string() + "'";
}

struct Instrument {
    std::string group;
    int level = 0;
    double x, y, w, h;
};

std::vector<Instrument> instruments(const fs::path& layout) {
    const std::string text = fovea::testing::read_file(layout);
    const QJsonDocument doc = QJsonDocument::fromJson(QByteArray::fromStdString(text));
    std::vector<Instrument> out;
    for (const auto& item : doc.object()["instruments"].toArray()) {
        const QJsonObject o = item.toObject();
        const QJsonArray r = o["rect"].toArray();
        out.push_back({o["group"].toString().toStdString(), o["level"].toInt(), r[0].toDouble(),
                       r[1].toDouble(), r[2].toDouble(), r[3].toDouble()});
    }
    return out;
}

// Pairs of instruments whose rectangles share more than half a pixel each way.
int overlaps(const std::vector<Instrument>& all) {
    int n = 0;
    for (std::size_t a = 0; a < all.size(); ++a)
        for (std::size_t b = a + 1; b < all.size(); ++b) {
            const Instrument &p = all[a], &q = all[b];
            if (p.w <= 0 || q.w <= 0) continue;
            if (p.x < q.x + q.w - 0.5 && q.x < p.x + p.w - 0.5 && p.y < q.y + q.h - 0.5 &&
                q.y < p.y + p.h - 0.5)
                ++n;
        }
    return n;
}

std::map<std::string, int> groups_of(const std::vector<Instrument>& all) {
    std::map<std::string, int> out;
    for (const auto& i : all) ++out[i.group];
    return out;
}

class GeneratedBoardCli : public ::testing::Test {
  protected:
    // render ARGS --out NAME.png --layout NAME.json: the instruments, none overlapping.
    std::vector<Instrument> render(const std::string& name, const std::string& args) {
        const fs::path json = dir_ / (name + ".json");
        const Result r = fovea("render " + args + " --size 1600x900 --out " +
                               quoted(dir_ / (name + ".png")) + " --layout " + quoted(json));
        EXPECT_EQ(r.exit_code, 0) << name << ": " << r.output;
        auto all = instruments(json);
        EXPECT_FALSE(all.empty()) << name << ": " << r.output;
        EXPECT_EQ(overlaps(all), 0) << name << ": " << all.size() << " instruments";
        return all;
    }
    // The demo vehicle on CAN for `seconds`, as candump -l writes it for vcan0.
    fs::path demo_log(int seconds) {
        const fs::path log = dir_ / "demo.log";
        if (fs::exists(log)) return log;
        const Result r = fovea("sim --out " + quoted(log) + " --for " + std::to_string(seconds) +
                               "s --interface vcan0");
        EXPECT_EQ(r.exit_code, 0) << r.output;
        return log;
    }
    fs::path copy_with(const fs::path& from, const std::string& name, const std::string& old,
                       const std::string& replacement) {
        std::string text = fovea::testing::read_file(from);
        const auto at = text.find(old);
        EXPECT_NE(at, std::string::npos) << old;
        if (at != std::string::npos) text.replace(at, old.size(), replacement);
        const fs::path out = dir_ / name;
        std::ofstream(out, std::ios::binary) << text;
        return out;
    }

    fovea::testing::TempDir dir_{"generated_board_cli"};
};

TEST_F(GeneratedBoardCli, TheModbusExampleRendersOneGroupAgainstPymodbus) {
    auto server = fovea::testing::PymodbusServer::tcp(0);
    ASSERT_TRUE(server) << "python3-pymodbus server did not start";
    const fs::path project = copy_with(kProjects / "modbus-loopback.toml", "modbus-loopback.toml",
                                       "port = 1502", "port = " + std::to_string(server->port()));
    const auto all = render("modbus", quoted(project) + " --at 1500ms --timeout 30s");
    EXPECT_EQ(groups_of(all).size(), 1u);
    EXPECT_EQ(groups_of(all).count("loopback_fast"), 1u);
}

TEST_F(GeneratedBoardCli, TheVcanExampleRendersAGroupPerMessageOnALog) {
    const fs::path log = demo_log(20);
    const auto all =
        render("vcan", quoted(kProjects / "vcan.toml") + " --log " + quoted(log) + " --at 15s");
    // demo.dbc's 41 messages, each with one signal: one group each.
    EXPECT_EQ(groups_of(all).size(), 41u);
}

TEST_F(GeneratedBoardCli, ASampleLogReplaysAndRendersWithoutAProject) {
    const fs::path samples = dir_ / "samples.csv";
    const Result ran = fovea("run --headless " + quoted(kSource / "models/demo/demo.toml") +
                             " --speed max --for 30s --samples " + quoted(samples));
    ASSERT_EQ(ran.exit_code, 0) << ran.output;
    const Result replayed = fovea("replay --log " + quoted(samples) + " --headless --speed max");
    EXPECT_EQ(replayed.exit_code, 0) << replayed.output;
    // The first argument may be the log itself.
    const Result positional = fovea("replay " + quoted(samples) + " --headless --speed max");
    EXPECT_EQ(positional.exit_code, 0) << positional.output;
    const auto all = render("samples", "--log " + quoted(samples) + " --at 20s");
    const auto groups = groups_of(all);
    // The demo's 41 signals by prefix: wheel_speed_*, tyre_pressure_*, engine_*, oil_*,
    // brake_*, fuel_*, cabin_* ... and the rest one each; gear, lambda, odometer and
    // headlights (no '_') share "signals".
    EXPECT_EQ(groups.size(), 28u) << all.size() << " instruments";
    for (const char* g : {"wheel", "tyre", "engine", "oil", "brake", "fuel", "signals"})
        EXPECT_EQ(groups.count(g), 1u) << g;
}

TEST_F(GeneratedBoardCli, NewFromKeepsTheTextAndAppendsTheBoard) {
    const fs::path project =
        copy_with(kProjects / "vcan.toml", "vcan.toml", "\"../../../models/demo/demo.dbc\"",
                  "\"" + (kSource / "models/demo/demo.dbc").string() + "\"");
    const std::string original = fovea::testing::read_file(project);
    const fs::path out = dir_ / "vcan-board.toml";
    const Result made = fovea("new " + quoted(out) + " --from " + quoted(project));
    ASSERT_EQ(made.exit_code, 0) << made.output;
    const std::string text = fovea::testing::read_file(out);
    ASSERT_GT(text.size(), original.size());
    EXPECT_EQ(text.substr(0, original.size()), original);  // byte for byte, comments too
    const std::string appended = text.substr(original.size());
    EXPECT_EQ(appended.find("\n# The board, generated by `fovea new --from`"), 0u) << appended;
    EXPECT_NE(appended.find("[[anchor]]"), std::string::npos);
    EXPECT_NE(appended.find("[[group]]"), std::string::npos);
    EXPECT_EQ(appended.find("[[bus]]"), std::string::npos);
    const Result generated_check = fovea("check " + quoted(project));
    EXPECT_EQ(generated_check.exit_code, 0) << generated_check.output;
    EXPECT_NE(generated_check.output.find("41 groups, generated: the file has no [[group]]"),
              std::string::npos)
        << generated_check.output;
    const Result written_check = fovea("check " + quoted(out));
    EXPECT_EQ(written_check.exit_code, 0) << written_check.output;
    EXPECT_NE(written_check.output.find("41 groups)"), std::string::npos) << written_check.output;
    // The file opens on the board the project was generated: the same layout.
    const fs::path log = demo_log(20);
    const auto generated = render("generated", quoted(project) + " --log " + quoted(log));
    const auto written = render("written", quoted(out) + " --log " + quoted(log));
    EXPECT_EQ(fovea::testing::read_file(dir_ / "generated.json"),
              fovea::testing::read_file(dir_ / "written.json"));
    EXPECT_EQ(groups_of(generated), groups_of(written));

    // Not over an existing file without --force; with it, the same bytes again.
    const Result again = fovea("new " + quoted(out) + " --from " + quoted(project));
    EXPECT_EQ(again.exit_code, 1);
    EXPECT_NE(again.output.find("--force overwrites it"), std::string::npos) << again.output;
    EXPECT_EQ(fovea("new " + quoted(out) + " --from " + quoted(project) + " --force").exit_code, 0);
    EXPECT_EQ(fovea::testing::read_file(out), text);
}

TEST_F(GeneratedBoardCli, NewFromRefusesProjectsWithGroupsAndFilesThatWouldMove) {
    const fs::path out = dir_ / "out.toml";
    // A project with groups is its own board.
    const Result board =
        fovea("new " + quoted(out) + " --from " + quoted(kSource / "models/demo/demo.toml"));
    EXPECT_EQ(board.exit_code, 1);
    EXPECT_NE(board.output.find("[[group]] tables already"), std::string::npos) << board.output;
    EXPECT_FALSE(fs::exists(out));
    // Its relative DBC path would name another file from here.
    const Result moved = fovea("new " + quoted(out) + " --from " + quoted(kProjects / "vcan.toml"));
    EXPECT_EQ(moved.exit_code, 1);
    EXPECT_NE(moved.output.find("would not open as"), std::string::npos) << moved.output;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out.string() + ".writing"));
    // --from with --dbc, or with neither, is a usage error.
    EXPECT_EQ(fovea("new " + quoted(out) + " --from " + quoted(kProjects / "vcan.toml") +
                    " --dbc " + quoted(kSource / "models/demo/demo.dbc"))
                  .exit_code,
              2);
    EXPECT_EQ(fovea("new " + quoted(out)).exit_code, 2);
}

}  // namespace
