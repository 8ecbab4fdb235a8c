// `fovea replay --from T1 --to T2` as a user runs it: its journal and sample rows are
// the full replay's rows with times in [T1, T2], byte for byte, on the demo scenario's
// CAN log (`fovea sim`), whose alarms fire before, inside and after the range; also when
// it starts from a checkpoint that `fovea index --project` kept, and when that file no
// longer fits (the project or the log changed).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/command.h"
#include "tests/support/csv_rows.h"
#include "tests/support/files.h"

namespace {

namespace fs = std::filesystem;

fovea::testing::CommandResult fovea(const std::string& args) {
    return fovea::testing::run_command(std::string(FOVEA_BIN) + " " + args);
}

const std::string kDemo = std::string(FOVEA_SOURCE_DIR) + "/models/demo/demo.toml";

using fovea::testing::rows_between;  // the demo log starts at 0

std::size_t lines(const std::string& text) {
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

class ReplayRange : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto sim = fovea("sim --out " + (dir / "demo.log").string());
        ASSERT_EQ(sim.exit_code, 0) << sim.output;
        const auto full = fovea(replay + " --speed max --alarms " + (dir / "full.csv").string() +
                                " --samples " + (dir / "full_samples.csv").string());
        ASSERT_EQ(full.exit_code, 0) << full.output;
        full_journal = fovea::testing::read_file(dir / "full.csv");
        full_samples = fovea::testing::read_file(dir / "full_samples.csv");
    }

    fovea::testing::TempDir dir{"replay_range"};
    const std::string replay =
        "replay " + kDemo + " --headless --log " + (dir / "demo.log").string();
    std::string full_journal, full_samples;
};

TEST_F(ReplayRange, RowsAreTheFullReplaysRowsInTheRange) {
    const auto part =
        fovea(replay + " --speed max --from 90s --to 145s --alarms " + (dir / "part.csv").string() +
              " --samples " + (dir / "part_samples.csv").string());
    ASSERT_EQ(part.exit_code, 0) << part.output;
    const std::string journal = fovea::testing::read_file(dir / "part.csv");
    EXPECT_EQ(journal, rows_between(full_journal, 90, 145));
    EXPECT_EQ(lines(journal), 6u) << "the header and five events: " << journal;
    EXPECT_GT(lines(rows_between(full_journal, 0, 90)), 3u) << "alarms fire before the range";
    EXPECT_GT(lines(rows_between(full_journal, 145, 240)), 3u) << "and after it";
    const std::string samples = fovea::testing::read_file(dir / "part_samples.csv");
    EXPECT_EQ(samples, rows_between(full_samples, 90, 145));
    EXPECT_GT(lines(samples), 80'000u);
}

// Both ends belong to the range: the tyre alarm at 54.031 s, and the oil pressure
// alarm at 120.112 s, which the engine finds at its next 10 ms tick (staleness), after
// --to: the replay plays one tick past --to.
TEST_F(ReplayRange, BothEndsAreInTheRangeEvenWhatIsFoundAfterTheEnd) {
    const auto part = fovea(replay + " --speed max --from 54.031s --to 120.112s --alarms " +
                            (dir / "part.csv").string());
    ASSERT_EQ(part.exit_code, 0) << part.output;
    const std::string journal = fovea::testing::read_file(dir / "part.csv");
    EXPECT_EQ(journal, rows_between(full_journal, 54.031, 120.112));
    EXPECT_NE(journal.find("\n54.031000,tyre_pressure_rl,TyrePressureLowRL"), std::string::npos)
        << journal;
    EXPECT_NE(journal.find("\n120.112000,oil_pressure,OilPressureStale"), std::string::npos)
        << journal;
}

// At the default speed (real time) what comes before --from goes out at once: 232 s of
// log in seconds, not minutes; the rows are the same, and --expect-alarms checks them.
TEST_F(ReplayRange, BeforeFromPlaysAtOnceAndExpectAlarmsChecksTheRange) {
    const auto start = std::chrono::steady_clock::now();
    const auto part =
        fovea(replay + " --from 220s --to 223s --alarms " + (dir / "part.csv").string());
    const auto wall = std::chrono::steady_clock::now() - start;
    ASSERT_EQ(part.exit_code, 0) << part.output;
    EXPECT_LT(wall, std::chrono::seconds(60)) << "generous: 3 s of the log at its pace";
    const std::string journal = fovea::testing::read_file(dir / "part.csv");
    EXPECT_EQ(journal, rows_between(full_journal, 220, 223));
    EXPECT_EQ(lines(journal), 2u) << journal;
    const auto checked = fovea(replay + " --speed max --from 220s --to 223s --expect-alarms " +
                               (dir / "part.csv").string());
    EXPECT_EQ(checked.exit_code, 0) << checked.output;
    EXPECT_NE(checked.output.find("the alarms match"), std::string::npos) << checked.output;
}

TEST_F(ReplayRange, UsageErrors) {
    const auto backwards = fovea(replay + " --from 100s --to 50s --alarms x.csv");
    EXPECT_EQ(backwards.exit_code, 2) << backwards.output;
    EXPECT_NE(backwards.output.find("--to is before --from"), std::string::npos)
        << backwards.output;
    const auto report = fovea(replay + " --from 10s --report " + (dir / "r.html").string());
    EXPECT_EQ(report.exit_code, 2) << report.output;
    const auto window =
        fovea("replay " + kDemo + " --log " + (dir / "demo.log").string() + " --from 10s");
    EXPECT_EQ(window.exit_code, 2) << window.output;
    EXPECT_NE(window.output.find("--from and --to need --headless"), std::string::npos)
        << window.output;
    const auto past_end =
        fovea(replay + " --speed max --from 200s --to 400s --alarms " + (dir / "end.csv").string());
    EXPECT_EQ(past_end.exit_code, 0) << past_end.output;
    EXPECT_NE(past_end.output.find("the logs end before --to"), std::string::npos)
        << past_end.output;
    EXPECT_EQ(fovea::testing::read_file(dir / "end.csv"), rows_between(full_journal, 200, 400));
}

// `fovea index --project` keeps a checkpoint every 10 s; the replay starts from the one
// before --from (it says so) and writes the full replay's rows in the range.
TEST_F(ReplayRange, FromAKeptCheckpointTheRowsAreTheSame) {
    const std::string log = (dir / "demo.log").string();
    const auto index = fovea("index --project " + kDemo + " " + log);
    ASSERT_EQ(index.exit_code, 0) << index.output;
    EXPECT_NE(index.output.find("checkpoints of " + kDemo + ", every 10 s of data time; kept in " +
                                log + ".fovea-checkpoints"),
              std::string::npos)
        << index.output;
    const auto part =
        fovea(replay + " --speed max --from 90s --to 145s --alarms " + (dir / "part.csv").string() +
              " --samples " + (dir / "part_samples.csv").string());
    ASSERT_EQ(part.exit_code, 0) << part.output;
    EXPECT_NE(part.output.find("fovea replay: from the kept checkpoint at 8"), std::string::npos)
        << part.output;
    EXPECT_EQ(part.output.find("playing the logs from the start"), std::string::npos)
        << part.output;
    const std::string journal = fovea::testing::read_file(dir / "part.csv");
    EXPECT_EQ(journal, rows_between(full_journal, 90, 145));
    EXPECT_EQ(lines(journal), 6u) << journal;
    EXPECT_EQ(fovea::testing::read_file(dir / "part_samples.csv"),
              rows_between(full_samples, 90, 145));
    // Both ends, the alarm found one tick after --to among them, from the checkpoint at 50 s.
    const auto ends = fovea(replay + " --speed max --from 54.031s --to 120.112s --alarms " +
                            (dir / "ends.csv").string());
    ASSERT_EQ(ends.exit_code, 0) << ends.output;
    EXPECT_NE(ends.output.find("from the kept checkpoint at 5"), std::string::npos) << ends.output;
    EXPECT_EQ(fovea::testing::read_file(dir / "ends.csv"),
              rows_between(full_journal, 54.031, 120.112));
}

// A limit edited in the project, or a log touched since, and the kept checkpoints are not
// used: the replay says why and plays from the start, with the right rows.
TEST_F(ReplayRange, AChangedProjectOrLogPlaysFromTheStart) {
    const fs::path demo = dir / "demo";
    fs::copy(fs::path(kDemo).parent_path(), demo);
    const std::string project = (demo / "demo.toml").string();
    const std::string log = (dir / "demo.log").string();
    const auto index = fovea("index --project " + project + " " + log);
    ASSERT_EQ(index.exit_code, 0) << index.output;

    std::string text = fovea::testing::read_file(project);
    const std::size_t limit = text.find("limit = 105.0");
    ASSERT_NE(limit, std::string::npos) << "CoolantHigh's limit in the demo";
    text.replace(limit, 13, "limit = 100.0");
    std::ofstream(project, std::ios::trunc) << text;
    const std::string edited = "replay " + project + " --headless --log " + log + " --speed max";
    const auto full = fovea(edited + " --alarms " + (dir / "edited_full.csv").string());
    ASSERT_EQ(full.exit_code, 0) << full.output;
    const std::string edited_journal = fovea::testing::read_file(dir / "edited_full.csv");
    const auto part =
        fovea(edited + " --from 90s --to 145s --alarms " + (dir / "edited.csv").string());
    ASSERT_EQ(part.exit_code, 0) << part.output;
    EXPECT_NE(part.output.find(log + ".fovea-checkpoints: made for another project, or the "
                                     "project, its DBCs or --bus changed since; playing the "
                                     "logs from the start"),
              std::string::npos)
        << part.output;
    EXPECT_EQ(fovea::testing::read_file(dir / "edited.csv"), rows_between(edited_journal, 90, 145));

    const auto again = fovea("index --project " + kDemo + " " + log);
    ASSERT_EQ(again.exit_code, 0) << again.output;
    fs::last_write_time(log, fs::last_write_time(log) + std::chrono::seconds(1));
    const auto touched =
        fovea(replay + " --speed max --from 90s --to 145s --alarms " + (dir / "t.csv").string());
    ASSERT_EQ(touched.exit_code, 0) << touched.output;
    EXPECT_NE(touched.output.find("the logs changed since it was written"), std::string::npos)
        << touched.output;
    EXPECT_EQ(fovea::testing::read_file(dir / "t.csv"), rows_between(full_journal, 90, 145));
}

}  // namespace
