#pragma once
// Helpers shared by the CAN tests: where the test data is, reading files, frames as CSV.

#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "adapters/can/frame_csv.h"
#include "adapters/can/log_reader.h"
#include "tests/support/files.h"

namespace fovea::adapters::can::test {

inline std::string data_path(const std::string& relative) {
    return (fovea::testing::test_data() / "can" / relative).string();
}

inline std::vector<CanFrame> read_all(LogReader& reader,
                                      std::vector<std::uint64_t>* lines = nullptr) {
    std::vector<CanFrame> frames;
    std::vector<CanFrame> batch(7);  // a small batch crosses batch boundaries often
    std::vector<std::uint64_t> batch_lines(batch.size());
    while (std::size_t n = reader.read(batch, batch_lines)) {
        frames.insert(frames.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(n));
        if (lines)
            lines->insert(lines->end(), batch_lines.begin(),
                          batch_lines.begin() + static_cast<std::ptrdiff_t>(n));
    }
    return frames;
}

inline std::string frames_csv(const LogReader& reader, const std::vector<CanFrame>& frames) {
    std::string out(kFrameCsvHeader);
    out += '\n';
    for (const auto& f : frames) append_frame_csv(out, f, reader.bus_names().at(f.bus));
    return out;
}

}  // namespace fovea::adapters::can::test
