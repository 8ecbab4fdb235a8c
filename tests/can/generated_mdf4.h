#pragma once
// MDF4 files written at test time by the test-only writer tests/support/mdf4_writer.py
// (run with Debian's /usr/bin/python3; it reads the candump log with python3-can), and
// where their blocks are, so a test can damage one.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/command.h"
#include "tests/support/files.h"

namespace fovea::adapters::can::test {

// The bytes of `variant` (mdf4_writer.py --list) of the frames of `candump`, in blocks
// of `records_per_block` records, with the writer's further `options`.
inline std::string written_mdf4(const std::string& variant, const std::string& candump,
                                int records_per_block = 64, const std::string& options = "") {
    fovea::testing::TempDir dir("mdf4_writer");
    const std::filesystem::path out = dir.path() / (variant + ".MF4");
    const auto r = fovea::testing::run_command(
        "/usr/bin/python3 " FOVEA_SOURCE_DIR "/tests/support/mdf4_writer.py --variant " + variant +
        " --records-per-block " + std::to_string(records_per_block) + " " + options +
        " --frames-from '" + candump + "' '" + out.string() + "'");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return r.exit_code == 0 ? fovea::testing::read_file(out) : std::string();
}

// The offsets of the blocks of `id` ("##DZ"): blocks start on 8-byte boundaries
// (ASAM MDF 4.1 section 4.4), which the writer keeps.
inline std::vector<std::uint64_t> blocks_of(const std::string& bytes, const std::string& id) {
    std::vector<std::uint64_t> at;
    for (std::uint64_t i = 0; i + id.size() <= bytes.size(); i += 8)
        if (bytes.compare(i, id.size(), id) == 0) at.push_back(i);
    return at;
}

}  // namespace fovea::adapters::can::test
