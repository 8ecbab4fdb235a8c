#include "adapters/can/recorder.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "adapters/can/candump.h"
#include "adapters/can/log_reader.h"
#include "tests/support/files.h"

namespace fovea::adapters::can {
namespace {

namespace fs = std::filesystem;
constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kT0 = 1'714'557'600'000'000'000;  // 2024-05-01T10:00:00Z

using fovea::testing::TempDir;

// Frame n of a deterministic mix: classic, extended, FD (with BRS), remote, error.
CanFrame test_frame(int n, std::int64_t t_ns) {
    CanFrame f;
    f.t_ns = t_ns;
    switch (n % 5) {
        case 0:
            f.id = 0x100 + n % 0x600;
            f.len = static_cast<std::uint8_t>(n % 9);
            break;
        case 1:
            f.id = 0x18FEF100u + n % 256;
            f.flags = CanFrame::kExtended;
            f.len = 8;
            break;
        case 2:
            f.id = 0x7E0;
            f.flags = CanFrame::kFd | CanFrame::kBrs;
            f.len = 64;
            break;
        case 3:
            f.id = 0x321;
            f.flags = CanFrame::kRemote;
            f.len = 4;
            break;
        case 4:
            f.id = 0x4;
            f.flags = CanFrame::kError;
            f.len = 8;
            break;
    }
    if (!f.remote())
        for (int i = 0; i < f.len; ++i) f.data[i] = static_cast<std::uint8_t>(n * 7 + i);
    return f;
}

std::vector<CanFrame> read_frames(const fs::path& file, LogStats* stats = nullptr) {
    auto reader = open_log(file, LogFormat::Candump);
    EXPECT_TRUE(reader.has_value());
    std::vector<CanFrame> frames;
    if (!reader) return frames;
    std::vector<CanFrame> batch(64);
    while (std::size_t n = (*reader)->read(batch))
        frames.insert(frames.end(), batch.begin(), batch.begin() + n);
    if (stats) *stats = (*reader)->stats();
    return frames;
}

// What a log line keeps of a frame: microseconds, as candump writes.
void expect_same_frame(const CanFrame& got, const CanFrame& want, int n) {
    EXPECT_EQ(got.t_ns, want.t_ns / 1000 * 1000) << "frame " << n;
    EXPECT_EQ(got.id, want.id) << "frame " << n;
    EXPECT_EQ(got.flags, want.flags) << "frame " << n;
    EXPECT_EQ(got.len, want.len) << "frame " << n;
    if (!want.remote()) {
        EXPECT_TRUE(std::equal(want.data.begin(), want.data.begin() + want.len, got.data.begin()))
            << "frame " << n;
    }
}

std::vector<fs::path> files_in(const fs::path& dir) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

TEST(Recorder, WritesEveryFrameAsACandumpLineWithNotesAsComments) {
    TempDir dir("recorder");
    RecorderConfig config{.dir = dir.path() / "rec", .bus = "body", .interface = "vcan0"};
    std::vector<CanFrame> sent;
    {
        Recorder r(config);
        for (int n = 0; n < 50; ++n) {
            sent.push_back(test_frame(n, kT0 + n * kMs + 123));
            r.frame(sent.back());
            if (n == 20)
                r.note(sent.back().t_ns,
                       "dropped 3 frames (kernel receive queue full; 3 in total)");
        }
        r.close(kT0 + 60 * kMs);
        EXPECT_EQ(r.stats().frames, 50u);
        EXPECT_EQ(r.stats().notes, 3u);  // header, the note, the closing line
        EXPECT_EQ(r.stats().files, 1u);
        ASSERT_EQ(r.files().size(), 1u);
        EXPECT_EQ(r.files()[0], config.dir / "body-20240501T100000Z.log");
    }
    const auto files = files_in(config.dir);
    ASSERT_EQ(files.size(), 1u);
    LogStats stats;
    const auto got = read_frames(files[0], &stats);
    ASSERT_EQ(got.size(), sent.size());
    for (std::size_t i = 0; i < sent.size(); ++i)
        expect_same_frame(got[i], sent[i], static_cast<int>(i));
    EXPECT_EQ(stats.malformed, 0u);
    EXPECT_EQ(stats.skipped, 3u);
    // canplayer (can-utils) replays only lines that start with '(' and skips the rest.
    std::istringstream lines(fovea::testing::read_file(files[0]));
    std::string line;
    int frames = 0, comments = 0;
    while (std::getline(lines, line)) {
        ASSERT_FALSE(line.empty());
        if (line[0] == '(')
            ++frames;
        else {
            EXPECT_EQ(line[0], '#') << line;
            EXPECT_LT(line.size(), 200u) << "canplayer's buffer holds about 200 bytes of comment";
            ++comments;
        }
    }
    EXPECT_EQ(frames, 50);
    EXPECT_EQ(comments, 3);
    EXPECT_NE(
        fovea::testing::read_file(files[0]).find("# (1714557600.020000) vcan0 dropped 3 frames"),
        std::string::npos);
}

TEST(Recorder, HoldsLinesUntilHalfTheFlushPeriodHasPassed) {
    TempDir dir("recorder");
    Recorder r({.dir = dir.path(), .bus = "b", .interface = "can0", .flush_ns = 1000 * kMs});
    EXPECT_EQ(r.poll_interval_ns(), 250 * kMs);
    r.frame(test_frame(0, kT0));
    r.frame(test_frame(1, kT0 + 100 * kMs));
    ASSERT_EQ(r.files().size(), 1u);
    const fs::path file = r.files()[0];
    r.poll(kT0 + 499 * kMs);
    EXPECT_EQ(fs::file_size(file), 0u) << "nothing is due yet";
    r.poll(kT0 + 500 * kMs);
    EXPECT_EQ(read_frames(file).size(), 2u);
    EXPECT_EQ(r.stats().flushes, 1u);
    // With poll() every poll_interval, no line waits longer than flush_ns.
    r.frame(test_frame(2, kT0 + 600 * kMs));
    for (std::int64_t now = kT0 + 600 * kMs; r.stats().flushes == 1; now += r.poll_interval_ns()) {
        r.poll(now);
        ASSERT_LE(now - (kT0 + 600 * kMs), 1000 * kMs);
    }
    EXPECT_EQ(read_frames(file).size(), 3u);
}

TEST(Recorder, WritesEarlierWhenTheBufferIsFull) {
    TempDir dir("recorder");
    Recorder r({.dir = dir.path(), .bus = "b", .interface = "can0", .flush_bytes = 4096});
    for (int n = 0; n < 200; ++n) r.frame(test_frame(n, kT0 + n));
    EXPECT_GE(r.stats().flushes, 3u);
    EXPECT_GT(fs::file_size(r.files()[0]), 3u * 4096);
}

TEST(Recorder, RotatesBySizeWithoutSplittingLinesOrLosingFrames) {
    TempDir dir("recorder");
    Recorder r({.dir = dir.path(),
                .bus = "b",
                .interface = "can0",
                .flush_bytes = 1000,
                .rotate_bytes = 8192});
    std::vector<CanFrame> sent;
    for (int n = 0; n < 1000; ++n) {
        sent.push_back(test_frame(n, kT0 + n * kMs));
        r.frame(sent.back());
    }
    r.close(kT0 + 1000 * kMs);
    const auto files = files_in(dir.path());
    EXPECT_EQ(files.size(), r.files().size());
    EXPECT_GT(files.size(), 5u);
    std::vector<CanFrame> got;
    for (const auto& f : r.files()) {
        EXPECT_LE(fs::file_size(f), 8192u) << f;
        LogStats stats;
        const auto part = read_frames(f, &stats);
        EXPECT_EQ(stats.malformed, 0u) << f;
        EXPECT_FALSE(part.empty()) << f;
        got.insert(got.end(), part.begin(), part.end());
    }
    ASSERT_EQ(got.size(), sent.size());
    for (std::size_t i = 0; i < sent.size(); ++i)
        expect_same_frame(got[i], sent[i], static_cast<int>(i));
}

TEST(Recorder, RotatesByDataTimeAndNamesFilesByTheirStart) {
    TempDir dir("recorder");
    Recorder r({.dir = dir.path(), .bus = "b", .interface = "can0", .rotate_ns = 1000 * kMs});
    for (int n = 0; n < 35; ++n) r.frame(test_frame(n, kT0 + n * 100 * kMs));  // 3.4 s of data
    r.close(kT0 + 3500 * kMs);
    ASSERT_EQ(r.files().size(), 4u);
    EXPECT_EQ(r.files()[0].filename(), "b-20240501T100000Z.log");
    EXPECT_EQ(r.files()[1].filename(), "b-20240501T100001Z.log");
    EXPECT_EQ(r.files()[3].filename(), "b-20240501T100003Z.log");
    EXPECT_EQ(read_frames(r.files()[0]).size(), 10u);
    EXPECT_EQ(read_frames(r.files()[3]).size(), 5u);
}

TEST(Recorder, NeverAppendsToAnExistingFile) {
    TempDir dir("recorder");
    for (int run = 0; run < 3; ++run) {
        Recorder r({.dir = dir.path(), .bus = "b", .interface = "can0"});
        r.frame(test_frame(run, kT0));
        r.close(kT0);
    }
    const auto files = files_in(dir.path());
    ASSERT_EQ(files.size(), 3u);
    EXPECT_EQ(files[0].filename(), "b-20240501T100000Z-2.log");
    EXPECT_EQ(files[2].filename(), "b-20240501T100000Z.log");
    for (const auto& f : files) EXPECT_EQ(read_frames(f).size(), 1u);
}

TEST(Recorder, CountsWhatItCannotWriteAndSaysWhy) {
    TempDir dir("recorder");
    const fs::path not_a_dir = dir.path() / "file";
    std::ofstream(not_a_dir) << "x";
    Recorder r({.dir = not_a_dir / "rec", .bus = "b", .interface = "can0"});
    for (int n = 0; n < 10; ++n) r.frame(test_frame(n, kT0 + n));
    r.flush();
    EXPECT_EQ(r.stats().lost_lines, 10u);
    EXPECT_EQ(r.stats().frames, 0u);
    EXPECT_GE(r.stats().write_errors, 1u);
    EXPECT_NE(r.stats().last_error.find("recorder: creating"), std::string::npos)
        << r.stats().last_error;
    EXPECT_NE(r.stats().last_error.find("Not a directory"), std::string::npos)
        << r.stats().last_error;
}

// A full disk, as the file size limit makes it (RLIMIT_FSIZE gives EFBIG where a full
// filesystem gives ENOSPC; the VM soak fills a real tmpfs): recording stops for good with
// the reason, one file only (no torn file per retry), and that file ends with a whole line.
TEST(Recorder, StopsForGoodWhenTheDiskIsFullAndLeavesTheFileWhole) {
    TempDir dir("recorder");
    constexpr rlim_t kLimit = 8192;
    rlimit before{};
    ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &before), 0);
    rlimit limited = before;
    limited.rlim_cur = kLimit;
    // Past the limit write(2) fails with EFBIG instead of killing us with SIGXFSZ.
    const auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &limited), 0);
    Recorder r({.dir = dir.path(), .bus = "b", .interface = "can0", .flush_bytes = 1024});
    constexpr int kFrames = 1000;
    for (int n = 0; n < kFrames; ++n) {
        const std::int64_t t = kT0 + n * 10 * kMs;  // 10 s in all: ten flush periods
        r.frame(test_frame(n, t));
        r.poll(t);
    }
    r.close(kT0 + kFrames * 10 * kMs);
    setrlimit(RLIMIT_FSIZE, &before);
    ::signal(SIGXFSZ, old_handler);

    const RecorderStats& st = r.stats();
    EXPECT_TRUE(st.stopped);
    EXPECT_NE(st.last_error.find("File too large; recording stopped"), std::string::npos)
        << st.last_error;
    ASSERT_EQ(files_in(dir.path()).size(), 1u) << "no new file after the disk filled";
    EXPECT_LE(fs::file_size(r.files()[0]), kLimit);
    EXPECT_EQ(fs::file_size(r.files()[0]), st.bytes) << "what failed to fit is cut off again";
    LogStats log;
    const auto frames = read_frames(r.files()[0], &log);
    EXPECT_EQ(log.malformed, 0u);
    ASSERT_EQ(frames.size(), st.frames);
    EXPECT_GT(st.frames, 10u);
    for (std::size_t n = 0; n < frames.size(); ++n)
        expect_same_frame(frames[n], test_frame(static_cast<int>(n), kT0 + n * 10 * kMs),
                          static_cast<int>(n));
    // Every line is in the file or counted lost: the frames and the header line.
    EXPECT_EQ(st.frames + st.lost_lines + st.notes, kFrames + 1u);
}

// A recorder process killed with SIGKILL while recording: the file holds, in order and
// with nothing torn before its last line, at least every frame it had reported flushed.
TEST(Recorder, FileReadsCleanlyAfterKill9UpToTheLastFlushedLine) {
    TempDir dir("recorder");
    int report[2];
    ASSERT_EQ(::pipe(report), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        ::close(report[0]);
        Recorder r({.dir = dir.path(),
                    .bus = "b",
                    .interface = "can0",
                    .flush_ns = 20 * kMs,
                    .flush_bytes = 1 << 20});
        std::uint64_t reported = 0;
        for (int n = 0;; ++n) {
            const std::int64_t t = kT0 + std::int64_t{n} * 100'000;  // 10 frames per ms of data
            r.frame(test_frame(n, t));
            r.poll(t);
            if (r.stats().flushes != reported) {
                reported = r.stats().flushes;
                const std::uint64_t frames = r.stats().frames;
                if (::write(report[1], &frames, sizeof frames) != sizeof frames) std::_Exit(3);
            }
            if (n % 64 == 0) ::usleep(100);
        }
    }
    ::close(report[1]);
    std::uint64_t flushed = 0, value = 0;
    for (int reports = 0; reports < 40 && ::read(report[0], &value, sizeof value) == sizeof value;
         ++reports)
        flushed = value;
    ASSERT_EQ(::kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status));
    ::close(report[0]);
    ASSERT_GT(flushed, 0u);

    const auto files = files_in(dir.path());
    ASSERT_EQ(files.size(), 1u);
    const std::string text = fovea::testing::read_file(files[0]);
    // A kill can land inside a write(2), tearing the line being written; everything up
    // to the last line break must be whole.
    const std::size_t whole = text.rfind('\n') + 1;
    ASSERT_GT(whole, 0u);
    fs::resize_file(files[0], whole);
    LogStats stats;
    const auto got = read_frames(files[0], &stats);
    EXPECT_EQ(stats.malformed, 0u);
    EXPECT_GE(got.size(), flushed);
    EXPECT_EQ(text.find("end of file"), std::string::npos)
        << "a killed recorder writes no closing line";
    for (std::size_t i = 0; i < got.size(); ++i) {
        expect_same_frame(
            got[i], test_frame(static_cast<int>(i), kT0 + static_cast<std::int64_t>(i) * 100'000),
            static_cast<int>(i));
        if (::testing::Test::HasFailure()) break;
    }
}

}  // namespace
}  // namespace fovea::adapters::can
