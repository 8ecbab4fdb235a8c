// MDF4 seeks as a user runs them: `fovea index` gives a real CANedge MDF4 log entries, and
// `fovea replay --from T1 --to T2` from a checkpoint that `fovea index --project` kept (so the
// log resumes at its index entry, inside the file) writes the full replay's journal rows in
// [T1, T2], byte for byte.

#include <gtest/gtest.h>

#include <algorithm>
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

// The finalized CANedge log: 5477 frames over 44.6 s, its first at 1627276799.721150 (UTC
// seconds); bus 2 carries ID 9 at 100 Hz, whose first and last bytes swing across the limits
// below, so that the alarms fire and clear all through the log.
const std::string kLog =
    std::string(FOVEA_SOURCE_DIR) + "/tests/data/can/logs/csselectronics__00000005-60FEB5A8.MF4";
constexpr double kFirstFrame = 1627276799.721150;

constexpr const char* kDbc = R"(VERSION ""

NS_ :

BS_:

BU_: X

BO_ 9 M9: 8 X
 SG_ b0 : 0|8@1+ (1,0) [0|255] "" X
 SG_ b7 : 56|8@1+ (1,0) [0|255] "" X
)";

constexpr const char* kProject = R"([project]
name = "mdf4 seek"

[[bus]]
name = "can2"
kind = "socketcan"
interface = "vcan0"
dbc = "m.dbc"

[[alarm]]
name = "B0High"
kind = "hi"
signal = "b0"
limit = 156.0
deadband = 1.0
priority = "high"
message = "b0 high"

[[alarm]]
name = "B7High"
kind = "hi"
signal = "b7"
limit = 127.5
priority = "low"
message = "b7 high"
)";

// The journal rows `from_s` to `to_s` after the log's first frame (the CSV has UTC seconds).
std::string rows_between(const std::string& csv, double from_s, double to_s) {
    return fovea::testing::rows_between(csv, from_s, to_s, kFirstFrame);
}

TEST(Mdf4SeekCli, IndexGivesEntriesAndARangedReplayFromACheckpointHasTheFullReplaysRows) {
    fovea::testing::TempDir dir("mdf4_seek_cli");
    const fs::path log = dir / "drive.MF4";
    fs::copy_file(kLog, log);
    std::ofstream(dir / "m.dbc") << kDbc;
    std::ofstream(dir / "p.toml") << kProject;
    const std::string project = (dir / "p.toml").string();

    const auto indexed = fovea("index " + log.string());
    ASSERT_EQ(indexed.exit_code, 0) << indexed.output;
    EXPECT_NE(indexed.output.find("MDF4, 5477 frames, 2 entries; index built"), std::string::npos)
        << indexed.output;

    const std::string replay = "replay " + project + " --log " + log.string() +
                               " --bus 2=can2 --headless --speed max --alarms ";
    const auto full = fovea(replay + (dir / "full.csv").string());
    ASSERT_EQ(full.exit_code, 0) << full.output;
    const std::string full_journal = fovea::testing::read_file(dir / "full.csv");

    const auto kept = fovea("index --project " + project + " --bus 2=can2 " + log.string());
    ASSERT_EQ(kept.exit_code, 0) << kept.output;
    // From 41 s: the checkpoint at 40.3 s, after the index entry at frame 4096 (33.3 s).
    const auto part = fovea(replay + (dir / "part.csv").string() + " --from 41s --to 44s");
    ASSERT_EQ(part.exit_code, 0) << part.output;
    EXPECT_NE(part.output.find("from the kept checkpoint at 40.279 s"), std::string::npos)
        << part.output;
    const std::string journal = fovea::testing::read_file(dir / "part.csv");
    EXPECT_EQ(journal, rows_between(full_journal, 41, 44));
    EXPECT_GT(std::count(journal.begin(), journal.end(), '\n'), 50) << journal;
    EXPECT_GT(rows_between(full_journal, 0, 41).size(), 10 * journal.size());
}

}  // namespace
