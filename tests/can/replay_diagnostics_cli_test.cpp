// `fovea replay --dbc` of a log whose damage costs every frame: the readers' located errors
// (file:line: or file:offset:) are printed before "the logs hold no CAN frame", which alone
// said nothing of where or why; the exit status stays 1 (input errors).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/can/generated_mdf4.h"
#include "tests/support/command.h"
#include "tests/support/files.h"

namespace {

namespace fs = std::filesystem;

const std::string kDbc = std::string(FOVEA_SOURCE_DIR) + "/tests/soak/damaged_logs.dbc";

fovea::testing::CommandResult replay(const fs::path& log) {
    return fovea::testing::run_command(std::string(FOVEA_BIN) + " replay --dbc " + kDbc +
                                       " --log " + log.string() + " --headless --speed max");
}

void write(const fs::path& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

TEST(CliReplay, ACandumpLogWhoseEveryLineIsDamagedSaysWhereAndWhy) {
    fovea::testing::TempDir dir("replay_all_damaged");
    const fs::path log = dir.path() / "damaged.log";
    write(log, "(1.0) can0 12G#00\n(2.0) can0 123#0011ZZ\n");
    const auto r = replay(log);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find(log.string() + ":1:12: error: the identifier must be"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find(log.string() + ":2:20: error: data must be pairs of hex digits"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("the logs hold no CAN frame"), std::string::npos) << r.output;
}

TEST(CliReplay, AnMdf4LogWhoseEveryBlockIsDamagedSaysWhereAndWhy) {
    fovea::testing::TempDir dir("replay_all_damaged_mdf4");
    std::string bytes = fovea::adapters::can::test::written_mdf4(
        "sorted-dl",
        std::string(FOVEA_SOURCE_DIR) + "/tests/data/can/logs/canboat__candumpSample3.txt", 1024);
    const auto blocks = fovea::adapters::can::test::blocks_of(bytes, "##DT");
    ASSERT_EQ(blocks.size(), 3u);  // 2368 records, 1024 a block
    for (const auto at : blocks) bytes[at + 3] = 'H';
    const fs::path log = dir.path() / "damaged.MF4";
    write(log, bytes);
    const auto r = replay(log);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    for (const auto at : blocks)
        EXPECT_NE(
            r.output.find(log.string() + ":" + std::to_string(at) +
                          ": error: expected a ##DT or ##DZ block of the data list at offset " +
                          std::to_string(at) + ", found ##DH"),
            std::string::npos)
            << r.output;
    EXPECT_NE(r.output.find("the logs hold no CAN frame"), std::string::npos) << r.output;
}

}  // namespace
