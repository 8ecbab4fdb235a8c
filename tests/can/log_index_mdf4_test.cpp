// MDF4 seek points (adapters/can/mdf4.h, "Resuming"): on the real CANedge files (finalized
// and unfinalized, sorted and unsorted data groups) a reader resumed at any point a read
// gives reads exactly the frames, positions and problems of the straight read from there
// on; the points survive the index file, and a seek finds the frames at or after its target.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "adapters/can/detail/byte_source.h"
#include "adapters/can/detail/mdf4_structure.h"
#include "adapters/can/log_index.h"
#include "adapters/can/log_index_file.h"
#include "adapters/can/log_reader.h"
#include "tests/can/deflated_mdf4.h"
#include "tests/can/generated_mdf4.h"
#include "tests/can/test_util.h"
#include "tests/support/files.h"

namespace fovea::adapters::can {
namespace {

using test::data_path;

constexpr const char* kMdf4Logs[] = {
    "csselectronics__00000001-60B621D9.MF4",
    "csselectronics__00000001-63BEF5CD.MF4",
    "csselectronics__00000005-60FEB5A8.MF4",
};

// Everything a read gives from where a reader stands: frames with their bus names and
// positions, then the problems reported on the way (the reader's own from `first_problem`).
struct Rest {
    std::string frames;
    std::vector<std::string> problems;
    std::uint64_t count = 0;
};

Rest read_rest(LogReader& reader, std::size_t first_problem = 0) {
    std::vector<std::uint64_t> positions;
    const std::vector<CanFrame> frames = test::read_all(reader, &positions);
    Rest rest;
    rest.count = frames.size();
    for (std::size_t i = 0; i < frames.size(); ++i) {
        std::string line;
        append_frame_csv(line, frames[i], reader.bus_names().at(frames[i].bus));
        rest.frames += fmt::format("{} @{}", line, positions[i]);
    }
    const auto& items = reader.diagnostics().items();
    for (std::size_t i = first_problem; i < items.size(); ++i)
        rest.problems.push_back(items[i].str());
    return rest;
}

std::unique_ptr<LogReader> open_or_fail(const std::filesystem::path& log) {
    auto reader = open_log(log);
    EXPECT_TRUE(reader.has_value()) << (reader ? "" : reader.error().str());
    return reader ? std::move(*reader) : nullptr;
}

// A reader of `log` from `index` at `t`, its frames before `t` dropped, reads what the
// straight read (`all`, by `straight`) holds from the first frame at or after `t`.
::testing::AssertionResult seeks_as_straight(const std::filesystem::path& log,
                                             const LogIndex& index, std::int64_t t,
                                             const std::vector<CanFrame>& all,
                                             const LogReader& straight) {
    auto at = open_log_at(log, index, t);
    if (!at) return ::testing::AssertionFailure() << at.error().str();
    std::vector<CanFrame> got = test::read_all(**at);
    std::erase_if(got, [&](const CanFrame& f) { return f.t_ns < t; });
    std::vector<CanFrame> want = all;
    std::erase_if(want, [&](const CanFrame& f) { return f.t_ns < t; });
    const std::string read = test::frames_csv(**at, got),
                      expected = test::frames_csv(straight, want);
    if (read == expected) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "seek to " << t << " read\n"
                                         << read << "expected\n"
                                         << expected;
}

// Reads `log` in batches of `batch` frames; after every batch a reader resumed at the point
// the straight one gives must read what the straight one reads from there. Returns the
// number of points checked.
std::size_t expect_every_point_resumes(const std::filesystem::path& log, std::size_t batch) {
    auto opened = open_or_fail(log);
    if (!opened) return 0;
    // Problems of the structure, found on opening, are a resumed reader's too.
    const std::size_t at_open = opened->diagnostics().items().size();
    auto straight = open_or_fail(log);
    const Rest whole = read_rest(*straight);
    auto reader = open_or_fail(log);
    std::vector<CanFrame> frames(batch);
    std::vector<std::uint64_t> positions(batch);
    std::uint64_t read = 0;
    std::size_t points = 0;
    std::string delivered;
    while (true) {
        const auto point = reader->resume_point();
        EXPECT_TRUE(point.has_value()) << "after " << read << " frames";
        if (!point) return points;
        auto resumed = open_or_fail(log);
        const auto ok = resumed->resume_at(*point);
        EXPECT_TRUE(ok.has_value()) << (ok ? "" : ok.error().str());
        const std::size_t problems_before = reader->diagnostics().items().size();
        const Rest rest = read_rest(*resumed, at_open);
        EXPECT_EQ(rest.count, whole.count - read) << "after " << read << " frames";
        EXPECT_EQ(delivered + rest.frames, whole.frames) << "after " << read << " frames";
        EXPECT_EQ(rest.problems,
                  std::vector<std::string>(
                      whole.problems.begin() + static_cast<std::ptrdiff_t>(problems_before),
                      whole.problems.end()))
            << "after " << read << " frames";
        EXPECT_EQ(resumed->stats().frames, whole.count - read);
        if (::testing::Test::HasFailure()) return points;
        ++points;
        const std::size_t n = reader->read(frames, positions);
        if (n == 0) return points;
        for (std::size_t i = 0; i < n; ++i) {
            std::string line;
            append_frame_csv(line, frames[i], reader->bus_names().at(frames[i].bus));
            delivered += fmt::format("{} @{}", line, positions[i]);
        }
        read += n;
    }
}

TEST(Mdf4Seek, EveryPointOfTheRealMdf4LogsResumesWithTheFramesOfAStraightRead) {
    for (const char* name : kMdf4Logs) {
        SCOPED_TRACE(name);
        const std::string log = data_path(std::string("logs/") + name);
        auto reader = open_or_fail(log);
        const std::uint64_t frames = read_rest(*reader).count;
        ASSERT_GT(frames, 1000u);
        // Batches of a prime size land everywhere in the reorder queue and the DZ blocks.
        EXPECT_GE(expect_every_point_resumes(log, 97), frames / 97);
    }
}

// The same with every DT and SD block deflated into a DZ block: a point inside a DZ block
// resumes there (the block inflated again).
TEST(Mdf4Seek, EveryPointResumesInsideDzBlocks) {
    fovea::testing::TempDir dir("mdf4_seek");
    for (const char* name : kMdf4Logs) {
        SCOPED_TRACE(name);
        const test::DeflatedMdf4 deflated(
            fovea::testing::read_file(data_path(std::string("logs/") + name)));
        ASSERT_GE(deflated.deflated(), 1);
        const auto log = dir / name;
        std::ofstream(log, std::ios::binary) << deflated.bytes();
        auto reader = open_or_fail(log);
        const Rest whole = read_rest(*reader);
        EXPECT_TRUE(whole.problems.empty()) << whole.problems.front();
        EXPECT_GE(expect_every_point_resumes(log, 97), whole.count / 97);
    }
}

// The unfinalized CANedge file (one unsorted data group, plain DT blocks) with one frame's
// time moved 30 s back, beyond the reorder window: it comes out late, in file order, and
// every point still resumes exactly (the queue hands such a frame on at once, so it never
// waits behind delivered ones; only another data group's earlier frame can hold it, and then
// resume_point() gives no point).
TEST(Mdf4Seek, AFrameMoreThanTheReorderWindowOutOfOrderStillResumesExactly) {
    std::string bytes = fovea::testing::read_file(data_path(std::string("logs/") + kMdf4Logs[0]));
    detail::ByteSource source(bytes);
    auto file = detail::mdf4::read_structure(source, "x");
    ASSERT_TRUE(file.has_value());
    const detail::mdf4::DataGroup* data_group = nullptr;
    const detail::mdf4::ChannelGroup* can_group = nullptr;
    for (const auto& dg : file->data_groups)
        for (const auto& g : dg.groups)
            if (dg.record_id_size > 0 && g.kind == detail::mdf4::GroupKind::CanData) {
                data_group = &dg;
                can_group = &g;
            }
    ASSERT_NE(can_group, nullptr);
    const detail::mdf4::Field& time = can_group->frame.time;
    ASSERT_FALSE(time.is_virtual);
    ASSERT_EQ(time.bit_offset, 0u);
    ASSERT_TRUE(time.conversion.kind == detail::mdf4::Conversion::Kind::Identity ||
                time.conversion.kind == detail::mdf4::Conversion::Kind::Linear);
    // The record of the frame in the middle (positions: record offsets in plain DT blocks).
    std::vector<std::uint64_t> positions;
    auto reader = read_log_memory(bytes, LogFormat::Mdf4);
    const std::vector<CanFrame> frames = test::read_all(*reader, &positions);
    std::size_t k = frames.size() / 2;
    const auto record_id = [&](std::size_t i) {
        std::uint64_t id = 0;
        std::memcpy(&id, bytes.data() + positions[i], data_group->record_id_size);
        return id;
    };
    while (k < frames.size() && record_id(k) != can_group->record_id) ++k;
    ASSERT_LT(k, frames.size());
    char* field = bytes.data() + positions[k] + data_group->record_id_size + time.byte_offset;
    const double a1 =
        time.conversion.kind == detail::mdf4::Conversion::Kind::Linear ? time.conversion.a1 : 1.0;
    if (time.data_type == 4 && time.bit_count == 64) {
        double raw;
        std::memcpy(&raw, field, 8);
        raw -= 30 / a1;
        std::memcpy(field, &raw, 8);
    } else {
        ASSERT_EQ(time.data_type, 0) << "an unsigned or double time channel";
        std::uint64_t raw = 0;
        std::memcpy(&raw, field, time.bit_count / 8);
        raw -= static_cast<std::uint64_t>(30 / a1);
        std::memcpy(field, &raw, time.bit_count / 8);
    }
    fovea::testing::TempDir dir("mdf4_seek");
    const auto log = dir / "late.MF4";
    std::ofstream(log, std::ios::binary) << bytes;
    EXPECT_GE(expect_every_point_resumes(log, 13), frames.size() / 13);
    // It does come out late: after frames more than 15 s after it (the queue trails by 10 s).
    auto late = open_or_fail(log);
    const std::vector<CanFrame> read = test::read_all(*late);
    ASSERT_EQ(read.size(), frames.size());
    const auto moved = std::find_if(read.begin(), read.end(), [&](const CanFrame& f) {
        return f.t_ns == frames[k].t_ns - 30'000'000'000;
    });
    ASSERT_NE(moved, read.end());
    ASSERT_NE(moved, read.begin());
    EXPECT_GT(std::prev(moved)->t_ns, moved->t_ns + 15'000'000'000);
}

// A file cut inside its data still stops at the same offset, with the same message, when
// the reader resumed before the cut.
TEST(Mdf4Seek, ACutFileStopsAtTheSameOffsetAfterAResume) {
    fovea::testing::TempDir dir("mdf4_seek");
    for (const char* name : kMdf4Logs) {
        SCOPED_TRACE(name);
        std::ifstream in(data_path(std::string("logs/") + name), std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const auto cut = dir / name;
        // Cuts through the data (a finalized file keeps some of its structure after it:
        // cuts there leave no frames to resume among).
        std::size_t cuts = 0;
        for (const double part : {0.95, 0.8, 0.67, 0.5, 0.3}) {
            std::ofstream(cut, std::ios::binary | std::ios::trunc)
                << bytes.substr(0, static_cast<std::size_t>(bytes.size() * part) + 5);
            auto straight = open_or_fail(cut);
            const Rest whole = read_rest(*straight);
            if (whole.count < 100 || whole.problems.empty()) continue;
            SCOPED_TRACE(fmt::format("cut at {}: {}", part, whole.problems.back()));
            ++cuts;
            expect_every_point_resumes(cut, 499);
        }
        EXPECT_GE(cuts, 2u);
    }
}

// An index with a point every few frames, through the index file and back, seeks in each
// log to the frames of a straight read from the first frame at or after the target.
TEST(Mdf4Seek, PointsKeptInTheIndexFileSeekToTheFramesOfAStraightRead) {
    fovea::testing::TempDir dir("mdf4_seek");
    for (const char* name : kMdf4Logs) {
        SCOPED_TRACE(name);
        const std::filesystem::path original = data_path(std::string("logs/") + name);
        const auto log = dir / name;
        std::filesystem::copy_file(original, log);
        auto built = build_log_index(log);
        ASSERT_TRUE(built.has_value()) << built.error().str();
        // The real files hold fewer than kFramesPerEntry frames: add entries every 300.
        LogIndex index = *built;
        index.entries.resize(1);
        auto reader = open_or_fail(log);
        std::vector<CanFrame> batch(300);
        std::vector<CanFrame> all;
        std::int64_t newest = std::numeric_limits<std::int64_t>::min();
        while (true) {
            const auto point = reader->resume_point();
            ASSERT_TRUE(point.has_value());
            const std::size_t n = reader->read(batch);
            if (n == 0) break;
            if (!all.empty() && batch[0].t_ns >= newest)
                index.entries.push_back({batch[0].t_ns, *point});
            all.insert(all.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(n));
            for (std::size_t i = 0; i < n; ++i) newest = std::max(newest, batch[i].t_ns);
        }
        ASSERT_GE(index.entries.size(), 5u);
        auto back = parse_log_index(format_log_index(index), "x.fovea-index");
        ASSERT_TRUE(back.has_value()) << back.error().str();
        ASSERT_EQ(*back, index);
        std::mt19937 rng(5);
        std::vector<std::int64_t> targets = {index.first_t_ns - 1, index.last_t_ns};
        for (int i = 0; i < 40; ++i) targets.push_back(all[rng() % all.size()].t_ns + i % 3);
        for (const LogIndexEntry& e : index.entries) targets.push_back(e.t_ns);
        for (const std::int64_t t : targets)
            EXPECT_TRUE(seeks_as_straight(log, *back, t, all, *reader));
        // The index kept beside the log is this version's: an older one is rebuilt.
        std::ofstream(index_beside(log)) << "fovea-log-index 2\n";
        auto kept = load_or_build_index(log);
        ASSERT_TRUE(kept.has_value());
        EXPECT_EQ(kept->origin, KeptIndex::Origin::Rebuilt);
        EXPECT_EQ(kept->index, *built);
    }
}

// A resume near the end reads the file from its data groups' restart positions on, and its
// VLSD source from its entry: less than half the file (reading from the VLSD data's start
// instead reads the whole file again, and the first frame of a fresh reader more than that).
TEST(Mdf4Seek, AResumeNearTheEndReadsLittleOfTheFile) {
    for (const char* name : {kMdf4Logs[0], kMdf4Logs[2]}) {
        SCOPED_TRACE(name);
        const std::string log = data_path(std::string("logs/") + name);
        auto straight = open_or_fail(log);
        std::vector<CanFrame> batch(read_rest(*straight).count * 9 / 10);
        auto reader = open_or_fail(log);
        ASSERT_EQ(reader->read(batch), batch.size());
        const auto point = reader->resume_point();
        ASSERT_TRUE(point.has_value());
        auto resumed = open_or_fail(log);
        ASSERT_TRUE(resumed->resume_at(*point).has_value());
        std::vector<CanFrame> ten(10);
        ASSERT_EQ(resumed->read(ten), 10u);
        EXPECT_LT(resumed->stats().bytes, std::filesystem::file_size(log) / 2);
    }
}

// A candump log of 52,096 frames for the large generated MDF4 files: the 2,368 frames of
// canboat__candumpSample3.txt (17.4 s) 22 times, copy k shifted by k * 20 s; frame i on
// can0 or can1 by i % 2 (two buses), every 7th an FD frame of its bytes padded to 12, and
// every 10th a remote frame (the writer's sorted layout puts those in a data group of their
// own: two data groups merged by time).
std::string large_candump() {
    std::ifstream in(data_path("logs/canboat__candumpSample3.txt"));
    std::vector<std::pair<std::int64_t, std::string>> frames;  // µs, ID#DATA
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] != '(') continue;
        const auto close = line.find(')'), dot = line.find('.');
        const auto rest = line.find(' ', line.find(' ') + 1);
        frames.emplace_back(std::stoll(line.substr(1, dot - 1)) * 1'000'000 +
                                std::stoll(line.substr(dot + 1, close - dot - 1)),
                            line.substr(rest + 1));
    }
    std::string out;
    std::size_t i = 0;
    for (int copy = 0; copy < 22; ++copy)
        for (const auto& [us, frame] : frames) {
            const auto hash = frame.find('#');
            std::string body = frame;
            if (i % 10 == 5) {
                body = frame.substr(0, hash) + "#R";
            } else if (i % 7 == 3) {
                std::string data = frame.substr(hash + 1);
                data.resize(24, '0');
                body = frame.substr(0, hash) + "##1" + data;
            }
            const std::int64_t t = us + copy * 20'000'000;
            out += fmt::format("({}.{:06}) can{} {}\n", t / 1'000'000, t % 1'000'000, i % 2, body);
            ++i;
        }
    return out;
}

// Large generated MDF4 files (the seek tests' real files hold at most 5,477 frames): many
// index entries, hundreds of DZ blocks, several data groups, an unsorted group of two buses.
// For each: a resume every 997 frames reads the straight read's frames; the index has at
// least 10 entries; a seek to 60 random times gives the frames from the first at or after it.
TEST(Mdf4Seek, LargeGeneratedLogsResumeAndSeekExactly) {
    fovea::testing::TempDir dir("mdf4_large");
    const auto candump = dir / "large.log";
    std::ofstream(candump) << large_candump();
    // sorted-dz: HL + DL of DZ blocks, one data group of data frames (classic and FD) and
    // one of remote frames; unsorted-vlsdcg-dz: one data group with record IDs, both buses,
    // DataBytes in a VLSD channel group, DZ blocks.
    for (const char* variant : {"sorted-dz", "unsorted-vlsdcg-dz"}) {
        SCOPED_TRACE(variant);
        const auto log = dir / (std::string(variant) + ".MF4");
        const std::string bytes = test::written_mdf4(variant, candump.string(), 512);
        std::ofstream(log, std::ios::binary) << bytes;
        EXPECT_GE(test::blocks_of(bytes, "##DZ").size(), 90u);
        EXPECT_EQ(test::blocks_of(bytes, "##DG").size(),
                  std::string(variant) == "sorted-dz" ? 2u : 1u);
        auto straight = open_or_fail(log);
        ASSERT_TRUE(straight);
        const std::vector<CanFrame> all = test::read_all(*straight);
        ASSERT_EQ(all.size(), 52'096u);
        EXPECT_TRUE(straight->diagnostics().items().empty()) << straight->diagnostics().str();
        EXPECT_EQ(straight->bus_names().size(), 2u);
        EXPECT_GE(expect_every_point_resumes(log, 997), all.size() / 997);

        auto built = build_log_index(log);
        ASSERT_TRUE(built.has_value()) << built.error().str();
        EXPECT_GE(built->entries.size(), 10u);
        std::mt19937 rng(11);
        for (int i = 0; i < 60; ++i) {
            const std::int64_t t = all[rng() % all.size()].t_ns + i % 3;
            ASSERT_TRUE(seeks_as_straight(log, *built, t, all, *straight));
        }
    }
}

// A lost data block (a DL member whose id is damaged, a DZ block failing its Adler-32
// check: mdf4_stream.h) is passed the same way after a resume: every point before, inside
// and after it reads the straight read's frames and its one error.
TEST(Mdf4Seek, EveryPointResumesAroundALostDataBlock) {
    fovea::testing::TempDir dir("mdf4_lost_block");
    const std::string candump = data_path("logs/canboat__candumpSample3.txt");
    for (const char* variant : {"sorted-dl", "unsorted-sd-dl", "sorted-dz"}) {
        SCOPED_TRACE(variant);
        std::string bytes = test::written_mdf4(variant, candump);
        if (std::string(variant) == "sorted-dz") {
            const auto dz = test::blocks_of(bytes, "##DZ");
            ASSERT_GE(dz.size(), 10u);
            std::uint64_t length = 0;
            std::memcpy(&length, bytes.data() + dz[6] + 8, 8);
            bytes[dz[6] + length - 1] ^= 0x40;  // the Adler-32 check
        } else {
            const auto dt = test::blocks_of(bytes, "##DT");
            ASSERT_GE(dt.size(), 10u);
            bytes[dt[6] + 3] = 'H';
        }
        const auto log = dir / (std::string(variant) + ".MF4");
        std::ofstream(log, std::ios::binary) << bytes;
        auto straight = open_or_fail(log);
        const Rest whole = read_rest(*straight);
        EXPECT_EQ(whole.count, 2368u - 64u);
        EXPECT_EQ(whole.problems.size(), 1u);
        EXPECT_GE(expect_every_point_resumes(log, 29), whole.count / 29);
    }
}

// Frames more than the reorder window late in two data groups: build_log_index leaves out
// the entry whose first frame is earlier than a frame before it, and seeks stay exact. The
// file: canboat__candumpSample3.txt 3 times (copy k shifted by k * 20 s, 7,104 frames),
// every 10th a remote frame; unsorted, one data group per kind (data, remote: record IDs
// both); the data frame at file index 5107 moved 30 s back and the remote frame after it
// 40 s back: the remote one is the 4,097th frame read, the first of the index's second
// batch. (The other case that leaves an entry out, resume_point() giving no point while
// the merge holds a late frame behind another group's, was not reached by any of 600
// placements of the two frames around 5,100 and stays covered by the reasoning in mdf4.h.)
TEST(Mdf4Seek, LateFramesInTwoDataGroupsLeaveTheirIndexEntryOut) {
    std::ifstream in(data_path("logs/canboat__candumpSample3.txt"));
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
        if (!line.empty() && line[0] == '(') lines.push_back(line);
    struct Line {
        std::int64_t us;
        std::string rest;
        bool remote;
    };
    std::vector<Line> frames;
    for (int copy = 0; copy < 3; ++copy)
        for (const auto& line : lines) {
            const auto close = line.find(')'), dot = line.find('.');
            std::string rest = line.substr(close + 2);
            const bool remote = frames.size() % 10 == 5;
            if (remote) rest = rest.substr(0, rest.find('#')) + "#R";
            frames.push_back({std::stoll(line.substr(1, dot - 1)) * 1'000'000 +
                                  std::stoll(line.substr(dot + 1, close - dot - 1)) +
                                  copy * 20'000'000,
                              rest, remote});
        }
    std::size_t late = 5107;
    while (frames[late].remote) ++late;
    std::size_t later = late + 1;
    while (!frames[later].remote) ++later;
    frames[late].us -= 30'000'000;
    frames[later].us -= 40'000'000;
    fovea::testing::TempDir dir("mdf4_held");
    const auto candump = dir / "held.log";
    {
        std::ofstream out(candump);
        for (const auto& f : frames)
            out << fmt::format("({}.{:06}) {}\n", f.us / 1'000'000, f.us % 1'000'000, f.rest);
    }
    const auto log = dir / "held.MF4";
    const std::string bytes =
        test::written_mdf4("unsorted-dt", candump.string(), 64, "--group-per-kind");
    ASSERT_EQ(test::blocks_of(bytes, "##DG").size(), 2u);
    std::ofstream(log, std::ios::binary) << bytes;

    auto straight = open_or_fail(log);
    const std::vector<CanFrame> all = test::read_all(*straight);
    ASSERT_EQ(all.size(), frames.size());
    auto reader = open_or_fail(log);
    std::vector<CanFrame> batch(kFramesPerEntry);
    ASSERT_EQ(reader->read(batch), batch.size());
    std::int64_t newest = std::numeric_limits<std::int64_t>::min();
    for (const auto& f : batch) newest = std::max(newest, f.t_ns);
    std::vector<CanFrame> next(1);
    ASSERT_EQ(reader->read(next), 1u);
    EXPECT_EQ(next[0].t_ns, frames[later].us * 1000);
    EXPECT_LT(next[0].t_ns, newest);

    auto built = build_log_index(log);
    ASSERT_TRUE(built.has_value()) << built.error().str();
    EXPECT_EQ(built->entries.size(), 1u);  // the start only
    std::mt19937 rng(3);
    for (int i = 0; i < 20; ++i) {
        const std::int64_t t = all[rng() % all.size()].t_ns;
        ASSERT_TRUE(seeks_as_straight(log, *built, t, all, *straight));
    }
}

// A point that does not fit the file's data groups is refused, not misread.
TEST(Mdf4Seek, APointThatDoesNotFitTheFileIsRefused) {
    auto a = open_or_fail(data_path(std::string("logs/") + kMdf4Logs[0]));
    std::vector<CanFrame> batch(50);
    a->read(batch);
    auto point = a->resume_point();
    ASSERT_TRUE(point.has_value());
    point->cursors.push_back(point->cursors.front());
    auto b = open_or_fail(data_path(std::string("logs/") + kMdf4Logs[0]));
    const auto refused = b->resume_at(*point);
    ASSERT_FALSE(refused.has_value());
    const std::size_t groups = point->cursors.size() - 1;
    EXPECT_EQ(refused.error().str(),
              fmt::format("{}: error: cannot resume this MDF4 log: the resume point holds {} "
                          "data groups, the file {}",
                          data_path(std::string("logs/") + kMdf4Logs[0]), groups + 1, groups));
    // A byte offset is another format's point.
    auto c = open_or_fail(data_path(std::string("logs/") + kMdf4Logs[0]));
    EXPECT_FALSE(c->resume_at({.offset = 100, .line = 7}).has_value());
}

}  // namespace
}  // namespace fovea::adapters::can
