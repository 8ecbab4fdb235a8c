// The log index: built over real files of every indexed format, a reader resumed at any
// entry gives exactly the frames a straight read gives from there, a seek never misses a
// frame at or after its target, and the kept index is reused, rebuilt when stale or
// damaged, and kept in the cache when the log's folder cannot take it.

#include "adapters/can/log_index.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "adapters/can/log_index_file.h"
#include "adapters/can/log_reader.h"
#include "adapters/can/log_writer.h"
#include "tests/can/test_util.h"
#include "tests/support/files.h"

namespace fovea::adapters::can {
namespace {

using test::data_path;
using test::read_all;

constexpr std::int64_t kStart = 1'700'000'000'000'000'000;

// `count` frames 1 ms apart on two buses, with random IDs and payloads.
std::vector<CanFrame> drive(std::size_t count) {
    std::mt19937 rng(7);
    std::vector<CanFrame> frames(count);
    for (std::size_t i = 0; i < count; ++i) {
        CanFrame& f = frames[i];
        f.t_ns = kStart + static_cast<std::int64_t>(i) * 1'000'000;
        f.id = rng() % 0x7FF;
        f.len = static_cast<std::uint8_t>(1 + rng() % 8);
        for (std::size_t b = 0; b < f.len; ++b) f.data[b] = static_cast<std::uint8_t>(rng());
        f.bus = static_cast<std::uint16_t>(i % 3 == 0);
    }
    return frames;
}

std::filesystem::path write_log(const std::filesystem::path& file, LogFormat format,
                                const std::vector<CanFrame>& frames) {
    auto writer = create_log_writer(file, format, kStart);
    EXPECT_TRUE(writer.has_value()) << (writer ? "" : writer.error().str());
    for (const CanFrame& f : frames) EXPECT_TRUE((*writer)->write(f, f.bus ? "can1" : "can0"));
    EXPECT_TRUE((*writer)->finish());
    return file;
}

// A TRC 2.1 log (PEAK's layout, as pythoncan__test_CanMessage_V2_1.trc has it).
std::filesystem::path write_trc(const std::filesystem::path& file,
                                const std::vector<CanFrame>& frames) {
    std::ofstream out(file);
    out << ";$FILEVERSION=2.1\n;$STARTTIME=44548.6028595139\n;$COLUMNS=N,O,T,B,I,d,R,L,D\n;\n";
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const CanFrame& f = frames[i];
        out << fmt::format("{:>7} {:>13.3f} DT {} {:>9X} Rx - {:<2}  ", i + 1,
                           static_cast<double>(f.t_ns - kStart) / 1e6, f.bus + 1, f.id, f.len);
        for (std::size_t b = 0; b < f.len; ++b) out << fmt::format(" {:02X}", f.data[b]);
        out << '\n';
    }
    return file;
}

std::vector<CanFrame> all_frames(const std::filesystem::path& log) {
    auto reader = open_log(log);
    EXPECT_TRUE(reader.has_value());
    return reader ? read_all(**reader) : std::vector<CanFrame>{};
}

// The frames from entry `e` on, as a reader resumed there reads them; bus indices are
// mapped back to names so that they compare with the straight read's.
std::string frames_from(const std::filesystem::path& log, const LogIndex& index,
                        std::int64_t t_ns) {
    auto reader = open_log_at(log, index, t_ns);
    EXPECT_TRUE(reader.has_value()) << (reader ? "" : reader.error().str());
    if (!reader) return {};
    std::vector<CanFrame> frames = read_all(**reader);
    std::erase_if(frames, [&](const CanFrame& f) { return f.t_ns < t_ns; });
    return test::frames_csv(**reader, frames);
}

std::string straight_from(const std::filesystem::path& log, std::int64_t t_ns) {
    auto reader = open_log(log);
    std::vector<CanFrame> frames = read_all(**reader);
    std::erase_if(frames, [&](const CanFrame& f) { return f.t_ns < t_ns; });
    return test::frames_csv(**reader, frames);
}

void expect_seeks_match(const std::filesystem::path& log, std::size_t frame_count) {
    auto index = build_log_index(log);
    ASSERT_TRUE(index.has_value()) << index.error().str();
    EXPECT_EQ(index->frames, frame_count);
    // One entry per kFramesPerEntry frames, the first at the start.
    EXPECT_EQ(index->entries.size(), (frame_count + kFramesPerEntry - 1) / kFramesPerEntry);
    ASSERT_FALSE(index->entries.empty());
    EXPECT_EQ(index->entries.front().at.offset, 0u);
    const std::vector<CanFrame> frames = all_frames(log);
    // Each entry's time is that of frame k * kFramesPerEntry.
    for (std::size_t k = 0; k < index->entries.size(); ++k)
        EXPECT_EQ(index->entries[k].t_ns, frames[k * kFramesPerEntry].t_ns) << k;
    // Seeks at, just after and between entries, and before the first frame.
    std::vector<std::int64_t> targets = {index->first_t_ns - 1, index->last_t_ns};
    for (const LogIndexEntry& e : index->entries)
        targets.insert(targets.end(), {e.t_ns, e.t_ns + 1, e.t_ns + 1'234'567'890});
    for (const std::int64_t t : targets) {
        SCOPED_TRACE(fmt::format("seek to {}", t));
        EXPECT_EQ(frames_from(log, *index, t), straight_from(log, t));
    }
}

TEST(LogIndex, CandumpAscTrcAndBlfResumeAtEveryEntryWithTheFramesOfAStraightRead) {
    fovea::testing::TempDir dir("log_index");
    const std::vector<CanFrame> frames = drive(3 * kFramesPerEntry + 100);
    // The BLF writer's 128 KiB containers end inside objects: resuming where an object
    // began in the container before is refused, so entries lie past those.
    for (const auto& [name, format] :
         {std::pair{"drive.log", LogFormat::Candump}, std::pair{"drive.asc", LogFormat::Asc},
          std::pair{"drive.blf", LogFormat::Blf}}) {
        SCOPED_TRACE(name);
        expect_seeks_match(write_log(dir / name, format, frames), frames.size());
    }
    SCOPED_TRACE("drive.trc");
    expect_seeks_match(write_trc(dir / "drive.trc", frames), frames.size());
}

// A BLF reader can resume after every object, in the first container, across the cut of
// an object between two containers, and in the last one; the next frames are the same.
TEST(LogIndex, ABlfResumesAfterEveryObjectWithTheFramesThatFollowIt) {
    fovea::testing::TempDir dir("log_index");
    const auto log = write_log(dir / "drive.blf", LogFormat::Blf, drive(6000));
    auto whole = open_log(log);
    const std::vector<CanFrame> all = read_all(**whole);
    ASSERT_EQ(all.size(), 6000u);
    auto reader = open_log(log);
    std::set<std::uint64_t> containers;
    CanFrame f;
    for (std::size_t k = 0; k < all.size(); ++k) {
        if (k > 0) {
            const auto point = (*reader)->resume_point();
            ASSERT_TRUE(point.has_value()) << k;
            containers.insert(point->offset);
            auto resumed = open_log(log);
            ASSERT_TRUE((*resumed)->resume_at(*point).has_value()) << k;
            std::vector<CanFrame> next(std::min<std::size_t>(20, all.size() - k));
            ASSERT_EQ((*resumed)->read(next), next.size()) << k;
            for (std::size_t i = 0; i < next.size(); ++i) {
                ASSERT_EQ(next[i].t_ns, all[k + i].t_ns) << k;
                ASSERT_EQ(next[i].id, all[k + i].id) << k;
                ASSERT_EQ(next[i].len, all[k + i].len) << k;
                ASSERT_EQ(next[i].data, all[k + i].data) << k;
                ASSERT_EQ((*resumed)->bus_names()[next[i].bus],
                          (*whole)->bus_names()[all[k + i].bus]);
            }
        }
        ASSERT_EQ((*reader)->read(std::span(&f, 1)), 1u);
    }
    EXPECT_GE(containers.size(), 2u);  // 6000 objects fill more than one 128 KiB container
    // A point that is no container is refused.
    auto wrong = open_log(log);
    EXPECT_FALSE((*wrong)->resume_at({.offset = 7, .inner = 0}).has_value());
}

TEST(LogIndex, RealLogsOfEveryFormatIndexTheirFramesAndSeekInThem) {
    for (const char* name :
         {"canboat__candumpSample3.txt", "pythoncan__logfile.asc",
          "mdf4converters__multiple_CAN.trc", "pythoncan__test_CanMessage_V1_1.trc",
          "pythoncan__issue_1905.blf", "csselectronics__00000001-63BEF5CD.MF4"}) {
        SCOPED_TRACE(name);
        const std::string log = data_path(std::string("logs/") + name);
        auto index = build_log_index(log);
        ASSERT_TRUE(index.has_value()) << index.error().str();
        const std::vector<CanFrame> frames = all_frames(log);
        EXPECT_EQ(index->frames, frames.size());
        ASSERT_FALSE(index->entries.empty());
        const std::int64_t middle = frames[frames.size() / 2].t_ns;
        EXPECT_EQ(frames_from(log, *index, middle), straight_from(log, middle));
    }
}

// `asc` with relative timestamps: each line's time minus that of the timestamped line
// before it (0 after a Begin or End line, as the reader counts), to the microsecond.
std::string to_relative_asc(const std::string& asc) {
    std::istringstream in(asc);
    std::string out, line;
    std::int64_t previous_us = 0;
    while (std::getline(in, line)) {
        const std::size_t begin = line.find_first_not_of(' ');
        const std::size_t end = line.find(' ', begin);
        const std::string first = begin == std::string::npos ? "" : line.substr(begin, end - begin);
        if (first == "Begin" || first == "End") previous_us = 0;
        const std::size_t dot = first.find('.');
        if (!first.empty() && (std::isdigit(first[0]) || first[0] == '-') &&
            dot != std::string::npos && first.size() - dot == 7) {
            const bool negative = first[0] == '-';
            const std::int64_t magnitude =
                std::stoll(first.substr(negative, dot - negative)) * 1'000'000 +
                std::stoll(first.substr(dot + 1));
            const std::int64_t us = negative ? -magnitude : magnitude;
            const std::int64_t delta = us - previous_us;
            previous_us = us;
            const std::int64_t d = delta < 0 ? -delta : delta;
            line = line.substr(0, begin) +
                   fmt::format("{}{}.{:06}", delta < 0 ? "-" : "", d / 1'000'000, d % 1'000'000) +
                   line.substr(end);
        } else if (first == "base") {
            line = "base hex  timestamps relative";
        }
        out += line + '\n';
    }
    return out;
}

// A real ASC log (status, statistic and error-frame lines between the frames, a Begin
// Triggerblock) in relative form reads as the absolute one, and resumes after every
// frame with the frames of a straight read: the resume point carries the time the next
// line counts from.
TEST(LogIndex, ARelativeAscLogResumesAfterEveryFrameWithTheTimesOfAStraightRead) {
    fovea::testing::TempDir dir("log_index");
    const std::string absolute = data_path("logs/pythoncan__logfile.asc");
    const auto log = dir / "relative.asc";
    {
        std::ifstream in(absolute);
        std::ofstream(log) << to_relative_asc(
            std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()));
    }
    const std::vector<CanFrame> all = all_frames(log);
    ASSERT_GT(all.size(), 10u);
    EXPECT_EQ(straight_from(log, 0), straight_from(absolute, 0));
    auto reader = open_log(log);
    CanFrame f;
    for (std::size_t k = 1; k < all.size(); ++k) {
        ASSERT_EQ((*reader)->read(std::span(&f, 1)), 1u);
        const auto point = (*reader)->resume_point();
        ASSERT_TRUE(point.has_value()) << k;
        auto resumed = open_log(log);
        ASSERT_TRUE((*resumed)->resume_at(*point).has_value()) << k;
        const std::vector<CanFrame> rest = read_all(**resumed);
        ASSERT_EQ(rest.size(), all.size() - k) << k;
        for (std::size_t i = 0; i < rest.size(); ++i) {
            ASSERT_EQ(rest[i].t_ns, all[k + i].t_ns) << k << " " << i;
            ASSERT_EQ(rest[i].id, all[k + i].id) << k << " " << i;
        }
    }
}

// A long relative-time ASC log gets an entry every kFramesPerEntry frames, kept in the
// index file with its time, and seeks in it find the frames of a straight read.
TEST(LogIndex, RelativeAscLogsGetAnEntryEveryBatchAndSeekInPlace) {
    fovea::testing::TempDir dir("log_index");
    std::vector<CanFrame> frames = drive(3 * kFramesPerEntry + 100);
    // Uneven gaps, so that each time depends on all the lines before.
    std::mt19937 rng(11);
    for (std::size_t i = 1; i < frames.size(); ++i)
        frames[i].t_ns = frames[i - 1].t_ns + 1000 * static_cast<std::int64_t>(1 + rng() % 5000);
    const auto absolute = write_log(dir / "absolute.asc", LogFormat::Asc, frames);
    const auto log = dir / "relative.asc";
    {
        std::ifstream in(absolute);
        std::ofstream(log) << to_relative_asc(
            std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()));
    }
    EXPECT_EQ(straight_from(log, 0), straight_from(absolute, 0));
    expect_seeks_match(log, frames.size());
    auto index = build_log_index(log);
    ASSERT_TRUE(index.has_value());
    EXPECT_NE(index->entries.back().at.time_ns, 0);
    auto back = parse_log_index(format_log_index(*index), "relative.asc.fovea-index");
    ASSERT_TRUE(back.has_value()) << back.error().str();
    EXPECT_EQ(*back, *index);
}

TEST(LogIndex, ASeekInALogOutOfOrderStillFindsEveryFrameAtOrAfterItsTarget) {
    fovea::testing::TempDir dir("log_index");
    std::vector<CanFrame> frames = drive(3 * kFramesPerEntry);
    // The first frame of the second batch comes late: no entry may start there.
    std::swap(frames[kFramesPerEntry - 1].t_ns, frames[kFramesPerEntry + 10].t_ns);
    const auto log = write_log(dir / "shuffled.log", LogFormat::Candump, frames);
    auto index = build_log_index(log);
    ASSERT_TRUE(index.has_value());
    EXPECT_EQ(index->entries.size(), 2u);  // the start and the third batch
    for (const std::int64_t t :
         {frames[kFramesPerEntry + 5].t_ns, frames[2 * kFramesPerEntry].t_ns})
        EXPECT_EQ(frames_from(log, *index, t), straight_from(log, t));
}

TEST(LogIndexFile, WrittenAndReadBackIsTheSameIndex) {
    fovea::testing::TempDir dir("log_index");
    const auto log = write_log(dir / "drive.log", LogFormat::Candump, drive(kFramesPerEntry * 2));
    auto index = build_log_index(log);
    ASSERT_TRUE(index.has_value());
    const std::string text = format_log_index(*index);
    auto back = parse_log_index(text, "drive.log.fovea-index");
    ASSERT_TRUE(back.has_value()) << back.error().str();
    EXPECT_EQ(*back, *index);
}

TEST(LogIndexFile, DamageAnywhereIsFoundAndLocated) {
    LogIndex index;
    index.log = {1000, 5};
    index.frames = 9000;
    index.entries = {{10, {0, 0}}, {20, {400, 4096}}, {30, {800, 8192}}};
    const std::string text = format_log_index(index);
    // A changed digit (the checksum finds it), a cut, a line too many, a foreign file.
    std::string digit = text;
    digit[digit.find("400")] = '5';
    auto changed = parse_log_index(digit, "x.fovea-index");
    ASSERT_FALSE(changed.has_value());
    EXPECT_EQ(changed.error().str(), "x.fovea-index:8:1: error: the checksum does not match");
    EXPECT_FALSE(parse_log_index(text.substr(0, text.size() - 10), "x").has_value());
    EXPECT_FALSE(parse_log_index(text + "entry 1 2 3\n", "x").has_value());
    auto foreign = parse_log_index("# candump\n", "x.fovea-index");
    ASSERT_FALSE(foreign.has_value());
    EXPECT_EQ(foreign.error().str(), "x.fovea-index:1:1: error: not a Fovea log index (version 3)");
    // Entries that cannot belong to the log, with a checksum that matches them.
    LogIndex beyond = index;
    beyond.entries.back().at.offset = 2000;
    EXPECT_FALSE(parse_log_index(format_log_index(beyond), "x").has_value());
    // An MDF4 data group's part on a candump entry, and an MDF4 entry without them.
    LogIndex foreign_part = index;
    foreign_part.entries.back().at.cursors.push_back(
        {.records_of = {1}, .variable = {0, 0}, .reported = {0}});
    EXPECT_TRUE(parse_log_index(format_log_index(index), "x").has_value());
    EXPECT_FALSE(parse_log_index(format_log_index(foreign_part), "x").has_value());
    LogIndex bare_mdf4 = index;
    bare_mdf4.format = LogFormat::Mdf4;
    for (LogIndexEntry& e : bare_mdf4.entries) e.at.offset = 0;
    EXPECT_FALSE(parse_log_index(format_log_index(bare_mdf4), "x").has_value());
}

TEST(LogIndexFile, KeptBesideTheLogReusedWhileItIsUnchangedAndRebuiltWhenItChanges) {
    fovea::testing::TempDir dir("log_index");
    const auto log = write_log(dir / "drive.log", LogFormat::Candump, drive(kFramesPerEntry + 1));
    auto first = load_or_build_index(log);
    ASSERT_TRUE(first.has_value()) << first.error().str();
    EXPECT_EQ(first->origin, KeptIndex::Origin::Built);
    EXPECT_EQ(first->file, index_beside(log));
    auto again = load_or_build_index(log);
    EXPECT_EQ(again->origin, KeptIndex::Origin::Reused);
    EXPECT_EQ(again->index, first->index);
    // More frames: the size changed.
    { std::ofstream(log, std::ios::app) << "(1700000099.000000) can0 123#11\n"; }
    auto grown = load_or_build_index(log);
    EXPECT_EQ(grown->origin, KeptIndex::Origin::Rebuilt);
    EXPECT_EQ(grown->index.frames, kFramesPerEntry + 2);
    EXPECT_NE(grown->note.find("the log changed"), std::string::npos) << grown->note;
    // The same size, another time: rebuilt too.
    std::filesystem::last_write_time(log,
                                     std::filesystem::last_write_time(log) - std::chrono::hours(1));
    EXPECT_EQ(load_or_build_index(log)->origin, KeptIndex::Origin::Rebuilt);
    // A damaged index file is rebuilt, never trusted.
    { std::ofstream(index_beside(log), std::ios::app) << "entry 1 2 3\n"; }
    auto repaired = load_or_build_index(log);
    EXPECT_EQ(repaired->origin, KeptIndex::Origin::Rebuilt);
    EXPECT_NE(repaired->note.find(index_beside(log).string() + ":"), std::string::npos);
    EXPECT_EQ(load_or_build_index(log)->origin, KeptIndex::Origin::Reused);
}

TEST(LogIndexFile, KeptInTheCacheWhenTheLogsFolderCannotTakeIt) {
    fovea::testing::TempDir dir("log_index");
    fovea::testing::TempDir cache("log_index_cache");
    const auto log = write_log(dir / "drive.log", LogFormat::Candump, drive(100));
    // The tests run as root, whom a read-only folder does not stop: a folder where the
    // index file would go does (a file cannot be renamed over a folder that holds one).
    std::filesystem::create_directories(index_beside(log) / "occupied");
    ::setenv("XDG_CACHE_HOME", cache.string().c_str(), 1);
    auto kept = load_or_build_index(log);
    ASSERT_TRUE(kept.has_value());
    EXPECT_EQ(kept->file, index_in_cache(log));
    EXPECT_EQ(kept->file.parent_path(), cache / "fovea");
    EXPECT_EQ(load_or_build_index(log)->origin, KeptIndex::Origin::Reused);
    ::unsetenv("XDG_CACHE_HOME");
}

TEST(LogIndexFile, AnUnreadableLogIsALocatedError) {
    auto kept = load_or_build_index("/nonexistent/drive.log");
    ASSERT_FALSE(kept.has_value());
    EXPECT_EQ(kept.error().str(),
              "/nonexistent/drive.log: error: cannot read the log: No such file or directory");
}

}  // namespace
}  // namespace fovea::adapters::can
