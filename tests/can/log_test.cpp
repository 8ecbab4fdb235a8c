#include "adapters/can/log_reader.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>
#include <cstdio>
#include <filesystem>

#include "adapters/can/asc.h"
#include "adapters/can/candump.h"
#include "adapters/can/detail/line_reader.h"
#include "tests/can/test_util.h"
#include "tests/support/files.h"

namespace fovea::adapters::can {
namespace {

using fovea::testing::read_file;
using test::data_path;
using test::frames_csv;
using test::read_all;

std::unique_ptr<LogReader> open_or_fail(const std::string& path) {
    auto r = open_log(path);
    EXPECT_TRUE(r.has_value()) << (r ? "" : r.error().str());
    return r ? std::move(*r) : nullptr;
}

// Each real log, read by Fovea, gives the frames python-can 4.1 reads from it (the
// expected files, with python-can's known mistakes corrected: see PROVENANCE.md).
class RealLog : public ::testing::TestWithParam<const char*> {};

TEST_P(RealLog, ReadsTheFramesPythonCanReads) {
    const std::string name = GetParam();
    auto reader = open_or_fail(data_path("logs/" + name));
    ASSERT_TRUE(reader);
    const auto frames = read_all(*reader);
    EXPECT_EQ(frames_csv(*reader, frames),
              read_file(data_path("expected/" + name + ".frames.csv")));
    EXPECT_EQ(reader->stats().malformed, 0u) << reader->diagnostics().str();
    EXPECT_EQ(reader->stats().frames, frames.size());
}

INSTANTIATE_TEST_SUITE_P(Logs, RealLog,
                         ::testing::Values("canboat__candumpSample3.txt",
                                           "canboat__candump-fast.txt", "prettyj1939__candump.log",
                                           "prettyj1939__test_dm1.log", "pythoncan__logfile.asc",
                                           "pythoncan__test_CanFdMessage.asc",
                                           "pythoncan__test_CanRemoteMessage.asc",
                                           "pythoncan__issue_1299.asc",
                                           "pythoncan__single_frame.asc"));

TEST(CandumpReader, SkipsCommentsAndBlankLinesAndCountsThem) {
    auto reader = open_or_fail(data_path("logs/canboat__candumpSample3.txt"));
    const auto frames = read_all(*reader);
    EXPECT_EQ(frames.size(), 2368u);
    EXPECT_EQ(reader->stats().skipped, 10u);  // 9 comment lines and a blank one
    EXPECT_EQ(reader->stats().records, 2378u);
    ASSERT_EQ(reader->bus_names().size(), 1u);
    EXPECT_EQ(reader->bus_names()[0], "slcan0");
}

TEST(CandumpReader, ReportsMalformedLinesWithLineAndColumnAndContinues) {
    const std::string text =
        "(1.000000) can0 123#11\n"
        "(1.000001) can0 12#11\n"                   // 2-digit ID
        "(1.000002) can0 123#1\n"                   // odd number of hex digits
        "(1.000003) can0 123#112233445566778899\n"  // 9 bytes
        "(1.00000x) can0 123#11\n"                  // bad timestamp
        "(1.000004) can0\n"                         // no frame
        "(1.000005) can0 800#11\n"                  // standard ID above 7FF
        "(1.000006) can0 123##\n"                   // FD without flags
        "(1.000007) can1 456#22\n";
    auto reader = read_log_memory(text, LogFormat::Candump, "t.log");
    std::vector<std::uint64_t> lines;
    const auto frames = read_all(*reader, &lines);
    ASSERT_EQ(frames.size(), 2u);
    EXPECT_EQ(lines, (std::vector<std::uint64_t>{1, 9}));
    EXPECT_EQ(frames[1].id, 0x456u);
    EXPECT_EQ(reader->bus_names().at(frames[1].bus), "can1");
    EXPECT_EQ(reader->stats().malformed, 7u);
    const auto& d = reader->diagnostics().items();
    ASSERT_EQ(d.size(), 7u);
    EXPECT_EQ(d[0].str(),
              "t.log:2:17: error: the identifier must be 3 (standard) or 8 (extended) hex digits "
              "before '#'");
    EXPECT_EQ(d[1].str(), "t.log:3:21: error: data must be pairs of hex digits");
    EXPECT_EQ(d[2].line, 4);
    EXPECT_EQ(d[2].message, "a classic CAN frame has at most 8 data bytes");
    EXPECT_EQ(d[3].column, 2);
    EXPECT_EQ(d[4].message, "missing the frame after the interface");
    EXPECT_EQ(d[5].message, "a standard identifier is at most 7FF");
    EXPECT_EQ(d[6].message, "a CAN FD frame needs a flags digit after '##'");
}

TEST(CandumpReader, ReadsFdRemoteErrorAndLen8DlcFrames) {
    const std::string text =
        "(1700000000.123456) vcan0 12345678##3"
        "000102030405060708090A0B0C0D0E0F\n"
        "(1700000000.123457) vcan0 1F334455#R4\n"
        "(1700000000.123458) vcan0 20000080#0000000000000000\n"
        "(1700000000.123459) vcan0 123#11.22.33\n"
        "(1700000000.123460) vcan0 123#1122334455667788_E R\n";  // trailing direction flag of newer
                                                                 // candump
    auto reader = read_log_memory(text, LogFormat::Candump);
    const auto f = read_all(*reader);
    ASSERT_EQ(f.size(), 5u) << reader->diagnostics().str();
    EXPECT_EQ(f[0].t_ns, 1700000000123456000);
    EXPECT_EQ(f[0].flags, CanFrame::kExtended | CanFrame::kFd | CanFrame::kBrs | CanFrame::kEsi);
    EXPECT_EQ(f[0].len, 16);
    EXPECT_EQ(f[0].data[15], 0x0F);
    EXPECT_EQ(f[1].flags, CanFrame::kExtended | CanFrame::kRemote);
    EXPECT_EQ(f[1].len, 4);
    EXPECT_EQ(f[2].flags, CanFrame::kError);
    EXPECT_EQ(f[2].id, 0x80u);  // CAN_ERR_BUSOFF
    EXPECT_EQ(f[3].len, 3);
    EXPECT_EQ(f[3].data[2], 0x33);
    EXPECT_EQ(f[4].len, 8);
}

TEST(CandumpReader, ReadsTheDefaultFormWithAndWithoutTimestamps) {
    const std::string text =
        " (1543509533.000838)  can0  123   [4]  01 02 03 04\n"
        "  can0  12345678   [2]  AA BB   '..'\n"
        " (000.000100)  can1  7FF  [12]  00 01 02 03 04 05 06 07 08 09 0A 0B\n"
        " (2018-11-29 16:38:53.000838)  can0  321   [3]  remote request\n"
        "  can0  20000004   [8]  00 04 00 00 00 00 00 00   ERRORFRAME\n"
        "  can0  123   [3]  01 02\n";  // one byte short: malformed
    auto reader = read_log_memory(text, LogFormat::Candump);
    const auto f = read_all(*reader);
    ASSERT_EQ(f.size(), 5u) << reader->diagnostics().str();
    EXPECT_EQ(f[0].t_ns, 1543509533000838000);
    EXPECT_EQ(f[0].len, 4);
    EXPECT_EQ(f[0].data[3], 4);
    EXPECT_EQ(f[1].t_ns, 0);
    EXPECT_TRUE(f[1].extended());
    EXPECT_EQ(f[1].data[1], 0xBB);
    EXPECT_EQ(f[2].t_ns, 100'000);
    EXPECT_TRUE(f[2].fd());
    EXPECT_EQ(f[2].len, 12);
    EXPECT_EQ(reader->bus_names().at(f[2].bus), "can1");
    EXPECT_EQ(f[3].t_ns, 1543509533000838000);  // 2018-11-29 16:38:53 UTC
    EXPECT_TRUE(f[3].remote());
    EXPECT_EQ(f[3].len, 3);
    EXPECT_TRUE(f[4].error());
    EXPECT_EQ(f[4].id, 4u);
    EXPECT_EQ(reader->stats().malformed, 1u);
    EXPECT_EQ(reader->diagnostics().items().at(0).line, 6);
}

TEST(LineReader, HandlesCrlfMissingLastNewlineAndOverlongLines) {
    const std::string path = ::testing::TempDir() + "/fovea_long_line.log";
    {
        std::FILE* out = std::fopen(path.c_str(), "wb");
        ASSERT_TRUE(out);
        std::fputs("(1.000000) can0 123#11\r\n", out);
        const std::string long_line(200'000, 'x');
        std::fputs(long_line.c_str(), out);
        std::fputs("\n(2.000000) can0 124#22", out);  // no final newline
        std::fclose(out);
    }
    auto reader = open_or_fail(path);
    const auto f = read_all(*reader);
    ASSERT_EQ(f.size(), 2u);
    EXPECT_EQ(f[1].id, 0x124u);
    EXPECT_EQ(reader->stats().malformed, 1u);
    EXPECT_EQ(reader->diagnostics().items().at(0).line, 2);
    std::filesystem::remove(path);
}

// A read that fails part way is an error_code (here: the descriptor is a directory).
TEST(LineReader, AFailedReadIsAnErrorCode) {
    detail::LineReader good("(1.000000) can0 123#11\n");
    std::string_view line;
    EXPECT_TRUE(good.next(line));
    EXPECT_FALSE(good.next(line));
    EXPECT_FALSE(good.io_error());
    const int fd = ::open(::testing::TempDir().c_str(), O_RDONLY | O_DIRECTORY);
    ASSERT_GE(fd, 0);
    detail::LineReader dir(fd);
    EXPECT_FALSE(dir.next(line));
    EXPECT_EQ(dir.io_error(), std::errc::is_a_directory);
    EXPECT_EQ(dir.io_error().message(), "Is a directory");
}

std::vector<CanFrame> varied_frames(std::size_t n) {
    std::vector<CanFrame> frames;
    for (std::size_t i = 0; i < n; ++i) {
        CanFrame f;
        f.t_ns = 1'700'000'000'000'000'000 + static_cast<std::int64_t>(i) * 1000;
        f.bus = static_cast<std::uint16_t>(i % 2);
        switch (i % 5) {
            case 0:
                f.id = static_cast<std::uint32_t>(i % 0x800);
                f.len = static_cast<std::uint8_t>(i % 9);
                break;
            case 1:
                f.id = static_cast<std::uint32_t>(i * 7919 % 0x20000000);
                f.flags = CanFrame::kExtended;
                f.len = 8;
                break;
            case 2:
                f.id = 0x123;
                f.flags = CanFrame::kFd | (i % 3 ? CanFrame::kBrs : 0);
                f.len = 64;
                break;
            case 3:
                f.id = 0x321;
                f.flags = CanFrame::kRemote;
                f.len = static_cast<std::uint8_t>(i % 9);
                break;
            case 4:
                f.id = 0x4;
                f.flags = CanFrame::kError;
                f.len = 8;
                break;
        }
        if (!f.remote())
            for (std::size_t b = 0; b < f.len; ++b)
                f.data[b] = static_cast<std::uint8_t>(i * 31 + b);
        frames.push_back(f);
    }
    return frames;
}

void expect_same_frames(const std::vector<CanFrame>& a, const std::vector<CanFrame>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].t_ns, b[i].t_ns) << i;
        EXPECT_EQ(a[i].id, b[i].id) << i;
        EXPECT_EQ(a[i].flags, b[i].flags) << i;
        EXPECT_EQ(a[i].len, b[i].len) << i;
        EXPECT_EQ(a[i].data, b[i].data) << i;
        if (::testing::Test::HasFailure()) return;
    }
}

std::string write_log(const std::vector<CanFrame>& frames, const std::string& name) {
    const std::string path = ::testing::TempDir() + "/" + name;
    std::FILE* out = std::fopen(path.c_str(), "wb");
    EXPECT_TRUE(out);
    CandumpWriter writer(out);
    writer.comment("written by the fovea tests");
    for (const auto& f : frames) EXPECT_TRUE(writer.write(f, f.bus ? "can1" : "can0"));
    EXPECT_TRUE(writer.flush());
    EXPECT_EQ(writer.frames_written(), frames.size());
    std::fclose(out);
    return path;
}

TEST(CandumpWriter, RoundTripsThroughTheReaderAcrossBlockBoundaries) {
    const auto frames = varied_frames(40'000);  // about 2 MB: crosses the 1 MiB read blocks
    const std::string path = write_log(frames, "fovea_roundtrip.log");
    auto reader = open_or_fail(path);
    const auto back = read_all(*reader);
    expect_same_frames(frames, back);
    EXPECT_EQ(reader->stats().malformed, 0u);
    EXPECT_EQ(reader->stats().skipped, 1u);
    EXPECT_EQ(reader->bus_names(), (std::vector<std::string>{"can0", "can1"}));
    std::filesystem::remove(path);
}

TEST(CandumpWriter, WritesTheCanUtilsForm) {
    CanFrame f;
    f.t_ns = 1'543'509'533'000'838'999;
    f.id = 0x1F334455;
    f.flags = CanFrame::kExtended | CanFrame::kRemote;
    f.len = 4;
    std::string s;
    append_candump_line(s, f, "can0");
    f = {};
    f.id = 0x12;
    f.flags = CanFrame::kFd | CanFrame::kBrs;
    f.len = 2;
    f.data[0] = 0xAB;
    f.data[1] = 0x0C;
    append_candump_line(s, f, "vcan1");
    f.flags |= CanFrame::kFdf | CanFrame::kEsi;  // the kernel's CANFD_FDF: "##7"
    append_candump_line(s, f, "vcan1");
    EXPECT_EQ(s,
              "(1543509533.000838) can0 1F334455#R4\n(0000000000.000000) vcan1 012##1AB0C\n"
              "(0000000000.000000) vcan1 012##7AB0C\n");
    auto reader = read_log_memory(s, LogFormat::Candump);
    const auto back = read_all(*reader);
    ASSERT_EQ(back.size(), 3u);
    EXPECT_EQ(back[1].flags, CanFrame::kFd | CanFrame::kBrs);
    EXPECT_EQ(back[2].flags, CanFrame::kFd | CanFrame::kBrs | CanFrame::kEsi | CanFrame::kFdf);
}

// can-utils' own parser (log2asc uses lib.c's parse_canframe, as canplayer does) reads
// what the writer wrote; its ASC output, read back by the ASC reader, gives the frames.
TEST(CandumpWriter, OutputIsReadByCanUtilsLog2asc) {
    auto frames = varied_frames(500);
    for (auto& f : frames) f.bus = 0;
    const std::string log = write_log(frames, "fovea_for_log2asc.log");
    const std::string asc = ::testing::TempDir() + "/fovea_from_log2asc.asc";
    const std::string command = "log2asc -I " + log + " -O " + asc + " can0 2>/dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0)
        << "log2asc (Debian can-utils) must be installed: make deps";
    auto reader = open_or_fail(asc);
    auto back = read_all(*reader);
    EXPECT_EQ(reader->stats().malformed, 0u) << reader->diagnostics().str();
    // ASC times count from the first frame; log2asc does not keep error frames' bits.
    const std::int64_t start = frames.front().t_ns;
    for (auto& f : frames) {
        f.t_ns -= start;
        if (f.error()) f.id = 0, f.len = 0, f.data = {};
    }
    for (auto& f : back)
        if (f.error()) f.flags = CanFrame::kError;
    expect_same_frames(frames, back);
    std::filesystem::remove(log);
    std::filesystem::remove(asc);
}

TEST(AscReader, ReadsDecimalBaseAndRelativeTimestamps) {
    const std::string text =
        "date Thu Apr 28 10:44:52.480 am 2022\n"
        "base dec  timestamps relative\n"
        "no internal events logged\n"
        "   0.500000 1  291             Rx   d 3 1 2 255\n"
        "   0.250000 2  1000x           Tx   d 1 16\n"
        "   0.250000 1  Statistic: D 0 R 0 XD 0 XR 0 E 0 O 0 B 0.00%\n"
        "   0.100000 1  291             Rx   d 3 1 2\n"  // one byte short
        "   0.100000 CANFD   1 Rx        291  Name   0 0 9 12 1 2 3 4 5 6 7 8 9 10 11 12 0 0 1000 "
        "0\n"
        "garbage here\n";
    auto reader = read_log_memory(text, LogFormat::Asc, "t.asc");
    const auto f = read_all(*reader);
    ASSERT_EQ(f.size(), 3u) << reader->diagnostics().str();
    EXPECT_EQ(f[0].t_ns, 500'000'000);
    EXPECT_EQ(f[0].id, 291u);
    EXPECT_EQ(f[0].data[2], 255);
    EXPECT_EQ(f[1].t_ns, 750'000'000);
    EXPECT_EQ(f[1].id, 1000u);
    EXPECT_TRUE(f[1].extended());
    EXPECT_EQ(reader->bus_names().at(f[1].bus), "2");
    EXPECT_EQ(f[2].t_ns, 1'200'000'000);
    EXPECT_TRUE(f[2].fd());
    EXPECT_EQ(f[2].len, 12);
    EXPECT_EQ(f[2].data[11], 12);
    EXPECT_EQ(reader->stats().skipped, 4u);
    EXPECT_EQ(reader->stats().malformed, 2u);
    EXPECT_EQ(reader->diagnostics().items().at(0).str(),
              "t.asc:7:44: error: fewer data bytes than the DLC says");
    EXPECT_EQ(reader->diagnostics().items().at(1).line, 9);
}

// A log copied while it was written ends in a line cut short: found by soak part b
// (tests/soak/damaged_replay.sh), where such a line used to be skipped without a word.
TEST(AscReader, ALineCutAfterItsTimestampOrChannelIsMalformed) {
    const std::string text =
        "base hex  timestamps absolute\n"
        "   0.500000 1  123             Rx   d 1 01\n"
        "   0.600000 1\n"
        "   0.700000 1  \n"
        "   0.800000\n"
        "   0.850000 1  18EB\n"  // "18EBFF00x" cut short: 0x18EB is no 11-bit identifier
        "   0.860000 1  Statistic: D 0 R 0 XD 0 XR 0 E 0 O 0 B 0.00%\n"
        "   0.900000 1  123             Rx   d 1 02\n";
    auto reader = read_log_memory(text, LogFormat::Asc, "cut.asc");
    const auto f = read_all(*reader);
    EXPECT_EQ(f.size(), 2u);
    EXPECT_EQ(reader->stats().malformed, 4u);
    EXPECT_EQ(reader->stats().skipped, 2u);  // the header and the statistics event
    ASSERT_EQ(reader->diagnostics().items().size(), 4u);
    EXPECT_EQ(reader->diagnostics().items().at(0).str(),
              "cut.asc:3:14: error: a channel and no event after it (a line cut short?)");
    EXPECT_EQ(reader->diagnostics().items().at(2).line, 5);
    EXPECT_EQ(reader->diagnostics().items().at(3).str(),
              "cut.asc:6:16: error: the identifier is out of range (11 bits, or 29 bits with x)");
}

TEST(OpenLog, ReportsAMissingFile) {
    auto r = open_log("/nonexistent/fovea.log");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().str().find("/nonexistent/fovea.log: error: cannot open the log"),
              std::string::npos);
}

}  // namespace
}  // namespace fovea::adapters::can
