// The candump, ASC and BLF writers: every real log written and read back gives its frames
// again (python_can_crosscheck.py also has python-can read what they write).

#include "adapters/can/log_writer.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "adapters/can/log_reader.h"
#include "tests/can/test_util.h"
#include "tests/support/files.h"

namespace fovea::adapters::can {
namespace {

using test::data_path;
using test::frames_csv;
using test::read_all;

struct Log {
    std::vector<CanFrame> frames;
    std::vector<std::string> buses;  // per frame
    std::optional<std::int64_t> start;
};

Log read_log(const std::string& path) {
    auto reader = open_log(path);
    EXPECT_TRUE(reader.has_value()) << (reader ? "" : reader.error().str());
    Log log;
    if (!reader) return log;
    log.frames = read_all(**reader);
    for (const auto& f : log.frames) log.buses.push_back((*reader)->bus_names()[f.bus]);
    log.start = (*reader)->measurement_start_ns();
    return log;
}

std::string written(const Log& log, LogFormat format, const std::filesystem::path& out,
                    std::vector<std::pair<std::string, std::uint32_t>>* channels = nullptr) {
    auto writer = create_log_writer(out, format, log.start);
    EXPECT_TRUE(writer.has_value()) << (writer ? "" : writer.error().str());
    if (!writer) return {};
    for (std::size_t i = 0; i < log.frames.size(); ++i)
        EXPECT_TRUE((*writer)->write(log.frames[i], log.buses[i]));
    EXPECT_TRUE((*writer)->finish());
    EXPECT_EQ((*writer)->frames_written(), log.frames.size());
    if (channels) *channels = (*writer)->channels();
    return out.string();
}

class RoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(RoundTrip, ThroughBlfAscAndCandumpGivesTheFramesAgain) {
    const Log original = read_log(data_path(std::string("logs/") + GetParam()));
    ASSERT_FALSE(original.frames.empty());
    fovea::testing::TempDir dir("writer");
    for (const LogFormat format : {LogFormat::Blf, LogFormat::Asc, LogFormat::Candump}) {
        SCOPED_TRACE(std::string(log_format_name(format)));
        std::vector<std::pair<std::string, std::uint32_t>> channels;
        const Log back = read_log(written(original, format, dir / "out", &channels));
        ASSERT_EQ(back.frames.size(), original.frames.size());
        // ASC times count from the start (the first frame's second when the log has none).
        std::int64_t shift = 0;
        if (format == LogFormat::Asc)
            shift = original.start ? *original.start
                                   : original.frames[0].t_ns / 1'000'000'000 * 1'000'000'000;
        for (std::size_t i = 0; i < original.frames.size(); ++i) {
            const CanFrame& a = original.frames[i];
            const CanFrame& b = back.frames[i];
            SCOPED_TRACE(i);
            const std::int64_t want =
                format == LogFormat::Blf ? a.t_ns : (a.t_ns - shift) / 1000 * 1000;  // to 1 us
            EXPECT_EQ(b.t_ns, want);
            EXPECT_EQ(b.id, a.id);
            // BLF's CAN_ERROR_EXT has no FD mark.
            const auto flags = [&](const CanFrame& f) {
                return format == LogFormat::Blf && f.error() ? f.flags & ~CanFrame::kFd : f.flags;
            };
            EXPECT_EQ(flags(b), flags(a));
            ASSERT_EQ(b.len, a.len);
            if (!a.remote()) {
                EXPECT_TRUE(std::equal(a.data.begin(), a.data.begin() + a.len, b.data.begin()));
            }
            if (format == LogFormat::Candump) {
                EXPECT_EQ(back.buses[i], original.buses[i]);
            } else {
                const auto it = std::find_if(channels.begin(), channels.end(), [&](const auto& c) {
                    return c.first == original.buses[i];
                });
                ASSERT_NE(it, channels.end());
                EXPECT_EQ(back.buses[i], std::to_string(it->second));
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Logs, RoundTrip,
                         ::testing::Values("canboat__candumpSample3.txt", "pythoncan__logfile.asc",
                                           "pythoncan__test_CanFdMessage.asc",
                                           "pythoncan__issue_1905.blf",
                                           "vectorblf__test_CanMessage.blf",
                                           "mdf4converters__multiple_CAN.trc",
                                           "pythoncan__test_CanMessage_V1_0_BUS1.trc",
                                           "csselectronics__00000001-63BEF5CD.MF4",
                                           "csselectronics__00000005-60FEB5A8.MF4"));

TEST(LogWriter, NumbersChannelsKeepingNumberedBuses) {
    fovea::testing::TempDir dir("channels");
    auto writer = create_log_writer(dir / "x.blf", LogFormat::Blf, 0);
    ASSERT_TRUE(writer.has_value());
    CanFrame f{};
    f.t_ns = 1;
    for (const char* bus : {"2", "can0", "1", "vcan1", "2"}) (*writer)->write(f, bus);
    EXPECT_TRUE((*writer)->finish());
    const std::vector<std::pair<std::string, std::uint32_t>> want = {
        {"2", 2}, {"can0", 1}, {"1", 3}, {"vcan1", 4}};
    EXPECT_EQ((*writer)->channels(), want);
}

TEST(LogWriter, AFrameBeforeTheStartIsCountedAsFailed) {
    fovea::testing::TempDir dir("before");
    for (const LogFormat format : {LogFormat::Blf, LogFormat::Asc}) {
        auto writer = create_log_writer(dir / "x", format, 10'000'000'000);
        ASSERT_TRUE(writer.has_value());
        CanFrame f{};
        f.t_ns = 5'000'000'000;
        EXPECT_FALSE((*writer)->write(f, "1"));
        f.t_ns = 11'000'000'000;
        EXPECT_TRUE((*writer)->write(f, "1"));
        EXPECT_TRUE((*writer)->finish());
        EXPECT_EQ((*writer)->frames_failed(), 1u);
        EXPECT_EQ((*writer)->frames_written(), 1u);
    }
}

TEST(LogWriter, BlfCannotGoToStandardOutputAndMdf4CannotBeWritten) {
    EXPECT_FALSE(create_log_writer("-", LogFormat::Blf, 0).has_value());
    const auto mdf = create_log_writer("x.mf4", LogFormat::Mdf4, 0);
    ASSERT_FALSE(mdf.has_value());
    EXPECT_NE(mdf.error().str().find("cannot be written"), std::string::npos);
}

}  // namespace
}  // namespace fovea::adapters::can
