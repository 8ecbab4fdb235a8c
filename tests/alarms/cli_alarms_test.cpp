// `fovea run --alarms` and `fovea replay` as a user runs them: the demo's journal is
// the golden one, the same on every run, and a recorded session replayed from its
// sample log gives the same journal byte for byte.

#include <gtest/gtest.h>

#include <unistd.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/command.h"
#include "tests/support/files.h"

namespace {

namespace fs = std::filesystem;

using Result = fovea::testing::CommandResult;

Result fovea(const std::string& args) {
    return fovea::testing::run_command(std::string(FOVEA_BIN) + " " + args);
}

const std::string kDemo = std::string(FOVEA_SOURCE_DIR) + "/models/demo/demo.toml";
const fs::path kGolden = fs::path(FOVEA_SOURCE_DIR) / "tests/alarms/golden/demo_journal.csv";

class AlarmCli : public ::testing::Test {
  protected:
    fovea::testing::TempDir dir{"alarm_cli"};
};

TEST_F(AlarmCli, RunWritesTheGoldenJournalTwiceIdentically) {
    const std::string run = "run --headless " + kDemo + " --speed max --for 240s --alarms ";
    const auto a = fovea(run + (dir / "a.csv").string());
    ASSERT_EQ(a.exit_code, 0) << a.output;
    const auto b = fovea(run + (dir / "b.csv").string());
    ASSERT_EQ(b.exit_code, 0) << b.output;
    const std::string first = fovea::testing::read_file(dir / "a.csv");
    EXPECT_EQ(first, fovea::testing::read_file(dir / "b.csv"));
    EXPECT_EQ(first, fovea::testing::read_file(kGolden))
        << "fovea run and the in-process replay disagree";
    EXPECT_NE(a.output.find("fovea: alarm 'CoolantHigh' (high): rtn_unack"), std::string::npos)
        << a.output;
    EXPECT_NE(a.output.find("0 flood(s)"), std::string::npos) << a.output;
    // The same run as a regression check: it matches the golden journal, and fails
    // (exit 3) against a journal with one event fewer.
    const auto checked = fovea("run --headless " + kDemo +
                               " --speed max --for 240s --expect-alarms " + kGolden.string());
    EXPECT_EQ(checked.exit_code, 0) << checked.output;
    EXPECT_NE(checked.output.find("fovea run: the alarms match"), std::string::npos)
        << checked.output;
    std::string shorter = fovea::testing::read_file(kGolden);
    shorter.erase(shorter.rfind('\n', shorter.size() - 2) + 1);  // the last event
    std::ofstream(dir / "shorter.csv") << shorter;
    const auto failed =
        fovea("run --headless " + kDemo + " --speed max --for 240s --expect-alarms " +
              (dir / "shorter.csv").string());
    EXPECT_EQ(failed.exit_code, 3) << failed.output;
    EXPECT_NE(failed.output.find("1 line differs"), std::string::npos) << failed.output;
}

// A log played onto a bus is stamped anew by the kernel: with --tolerance the rows match
// when their times, each from its journal's first row, differ by at most that much.
TEST_F(AlarmCli, ToleranceMatchesShiftedTimesWithinItAndNamesARowBeyond) {
    std::istringstream golden(fovea::testing::read_file(kGolden));
    std::vector<std::string> rows;
    for (std::string line; std::getline(golden, line);) rows.push_back(line);
    ASSERT_GT(rows.size(), 5u);
    // Every time 1000 s later, row 3 (line 4) also `late` seconds later than the others.
    auto shifted = [&](double late) {
        const fs::path file = dir / ("shifted_" + std::to_string(late) + ".csv");
        std::ofstream out(file);
        for (std::size_t i = 0; i < rows.size(); ++i) {
            if (i == 0) {
                out << rows[i] << "\n";
                continue;
            }
            const std::size_t comma = rows[i].find(',');
            const double t = std::stod(rows[i].substr(0, comma)) + 1000.0 + (i == 3 ? late : 0);
            std::string rest = rows[i].substr(comma);
            if (i == 4) {  // another value (the frame before the delay ran out): still a match
                const std::size_t at = rest.find(",unack,") + 7;
                rest.replace(at, rest.find(',', at) - at, "99.5");
            }
            std::array<char, 32> time{};
            std::snprintf(time.data(), time.size(), "%.6f", t);
            out << time.data() << rest << "\n";
        }
        return file.string();
    };
    const std::string run = "run --headless " + kDemo + " --speed max --for 240s --expect-alarms ";
    const auto within = fovea(run + shifted(0.03) + " --tolerance 50ms");
    EXPECT_EQ(within.exit_code, 0) << within.output;
    const auto beyond = fovea(run + shifted(0.08) + " --tolerance 50ms");
    EXPECT_EQ(beyond.exit_code, 3) << beyond.output;
    EXPECT_NE(beyond.output.find(shifted(0.08) + ":4: expected: "), std::string::npos)
        << beyond.output;
    EXPECT_NE(beyond.output.find("2 lines differ"), std::string::npos)  // expected and given
        << beyond.output;
    const auto exact = fovea(run + shifted(0.0));
    EXPECT_EQ(exact.exit_code, 3) << exact.output;  // without --tolerance times must be equal
    const auto alone = fovea("run --headless " + kDemo + " --for 1s --tolerance 50ms");
    EXPECT_EQ(alone.exit_code, 2) << alone.output;  // a usage error
    EXPECT_NE(alone.output.find("--tolerance requires --expect-alarms"), std::string::npos)
        << alone.output;
}

// The "done when": the demo scenario as a CAN log (fovea sim), replayed through
// the demo DBC, gives the expected alarms at the expected times - at full speed and
// paced, twice identically.
TEST_F(AlarmCli, ReplayOfTheDemoCanLogGivesTheGoldenJournalAtAnySpeed) {
    const auto sim = fovea("sim --out " + (dir / "demo.log").string());
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    const std::string replay =
        "replay " + kDemo + " --headless --log " + (dir / "demo.log").string();
    const auto fast = fovea(replay + " --speed max --alarms " + (dir / "max.csv").string());
    ASSERT_EQ(fast.exit_code, 0) << fast.output;
    EXPECT_NE(fast.output.find("0 unknown frames, 0 on unmapped buses, 0 malformed lines"),
              std::string::npos)
        << fast.output;
    const auto again = fovea(replay + " --speed max --alarms " + (dir / "again.csv").string());
    ASSERT_EQ(again.exit_code, 0) << again.output;
    const auto paced = fovea(replay + " --speed 120 --alarms " + (dir / "paced.csv").string());
    ASSERT_EQ(paced.exit_code, 0) << paced.output;
    const std::string golden = fovea::testing::read_file(kGolden);
    EXPECT_EQ(fovea::testing::read_file(dir / "max.csv"), golden);
    EXPECT_EQ(fovea::testing::read_file(dir / "again.csv"), golden);
    EXPECT_EQ(fovea::testing::read_file(dir / "paced.csv"), golden)
        << "2 s of wall time instead of 0.2 s, same journal";
}

TEST_F(AlarmCli, AReplayOfTheRecordedSamplesGivesTheSameJournal) {
    const auto live =
        fovea("run --headless " + kDemo + " --speed max --for 240s --samples " +
              (dir / "samples.csv").string() + " --alarms " + (dir / "live.csv").string());
    ASSERT_EQ(live.exit_code, 0) << live.output;
    for (const char* name : {"replay1.csv", "replay2.csv"}) {
        const auto r = fovea("replay " + kDemo + " --headless --speed max --log " +
                             (dir / "samples.csv").string() + " --alarms " + (dir / name).string());
        ASSERT_EQ(r.exit_code, 0) << r.output;
        EXPECT_NE(r.output.find("errors) in 41 signals"), std::string::npos) << r.output;
        EXPECT_EQ(fovea::testing::read_file(dir / name),
                  fovea::testing::read_file(dir / "live.csv"))
            << name;
    }
}

TEST_F(AlarmCli, ReplayReportsBadLogLinesWithTheirPlaceAndFailsTheRun) {
    std::ofstream(dir / "bad.csv") << "time,signal,value,unit,quality\n"
                                      "0.000000,coolant_temp,90,degC,good\n"
                                      "0.100000,warp_core,1,,good\n"
                                      "0.200000,coolant_temp,hot,degC,good\n";
    const auto r =
        fovea("replay " + kDemo + " --headless --speed max --log " + (dir / "bad.csv").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("bad.csv:3:10: error: signal 'warp_core' is not in the project"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("bad.csv:4:23: error: \"hot\" is not a number"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("replayed 1 of 3 rows (2 errors)"), std::string::npos) << r.output;
}

// A regression check: --expect-alarms passes on the golden journal, and against a
// journal with one event changed and one missing it exits with 3 and names each line
// as a diff does (the missing event does not shift every later line into a difference).
TEST_F(AlarmCli, ExpectAlarmsPassesOnTheGoldenJournalAndNamesEachDifference) {
    const auto sim = fovea("sim --out " + (dir / "demo.log").string());
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    const std::string replay = "replay " + kDemo + " --speed max --log " +
                               (dir / "demo.log").string() + " --expect-alarms ";
    const auto same = fovea(replay + kGolden.string());
    EXPECT_EQ(same.exit_code, 0) << same.output;
    EXPECT_NE(same.output.find("the alarms match"), std::string::npos) << same.output;

    std::istringstream golden(fovea::testing::read_file(kGolden));
    std::vector<std::string> rows;
    for (std::string line; std::getline(golden, line);) rows.push_back(line);
    ASSERT_GT(rows.size(), 8u);
    const std::string changed = rows[2], missing = rows[5];
    rows[2].replace(rows[2].find(",high,"), 6, ",low,");
    rows.erase(rows.begin() + 5);
    {
        std::ofstream out(dir / "expected.csv");
        for (const auto& r : rows) out << r << "\r\n";  // written on Windows: CRLF is fine
    }
    const auto differs = fovea(replay + (dir / "expected.csv").string());
    EXPECT_EQ(differs.exit_code, 3) << differs.output;
    const std::string at = (dir / "expected.csv").string();
    EXPECT_NE(differs.output.find(at + ":3: expected: " + rows[2] + "\n"), std::string::npos)
        << differs.output;
    EXPECT_NE(differs.output.find(at + ":3: this run: " + changed + "\n"), std::string::npos)
        << differs.output;
    EXPECT_NE(differs.output.find(at + ":6: this run: " + missing + "\n"), std::string::npos)
        << differs.output;
    EXPECT_NE(differs.output.find("3 lines differ; " + std::to_string(rows.size() - 1) +
                                  " events expected, " + std::to_string(rows.size()) + " given"),
              std::string::npos)
        << differs.output;

    const auto absent = fovea(replay + (dir / "absent.csv").string());
    EXPECT_EQ(absent.exit_code, 1) << absent.output;
    EXPECT_NE(absent.output.find("cannot read the expected journal"), std::string::npos)
        << absent.output;
    const auto not_a_journal = fovea(replay + (dir / "demo.log").string());
    EXPECT_EQ(not_a_journal.exit_code, 1) << not_a_journal.output;
    EXPECT_NE(not_a_journal.output.find("demo.log:1: not an alarm journal"), std::string::npos)
        << not_a_journal.output;
}

TEST_F(AlarmCli, ReplayUsageErrors) {
    EXPECT_EQ(fovea("replay " + kDemo).exit_code, 2) << "no log";
    EXPECT_EQ(fovea("replay --log x.log").exit_code, 2) << "no project for a CAN log";
    // A sample log needs no project (issue #25): one that is not there is an input error.
    const auto absent_samples = fovea("replay --log x.csv --headless");
    EXPECT_EQ(absent_samples.exit_code, 1) << absent_samples.output;
    EXPECT_NE(absent_samples.output.find("x.csv: error: no such file"), std::string::npos)
        << absent_samples.output;
    EXPECT_EQ(fovea("replay " + kDemo + " --log x.csv --speed fast").exit_code, 2);
    EXPECT_EQ(fovea("replay --help").exit_code, 0);
}

}  // namespace
