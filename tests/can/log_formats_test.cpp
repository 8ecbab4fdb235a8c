// The TRC, BLF and MDF4 readers against the documented content of real files (see
// tests/data/can/PROVENANCE.md; python_can_crosscheck.py compares them with python-can),
// detection by content, and files cut off or garbled.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>

#include <zlib.h>

#include "adapters/can/detail/byte_source.h"
#include "adapters/can/detail/le_bytes.h"
#include "adapters/can/detail/mdf4_stream.h"
#include "adapters/can/log_format.h"
#include "adapters/can/log_reader.h"
#include "adapters/can/log_writer.h"
#include "tests/can/deflated_mdf4.h"
#include "tests/can/generated_mdf4.h"
#include "tests/can/test_util.h"
#include "tests/support/files.h"

namespace fovea::adapters::can {
namespace {

using fovea::testing::read_file;
using test::data_path;
using test::DeflatedMdf4;
using test::frames_csv;
using test::read_all;

struct Read {
    std::unique_ptr<LogReader> reader;
    std::vector<CanFrame> frames;
    std::vector<std::uint64_t> positions;
};

Read read_path(const std::string& path) {
    Read r;
    auto opened = open_log(path);
    EXPECT_TRUE(opened.has_value()) << (opened ? "" : opened.error().str());
    if (!opened) return r;
    r.reader = std::move(*opened);
    r.frames = read_all(*r.reader, &r.positions);
    return r;
}

Read read_bytes(const std::string& bytes, LogFormat format) {
    Read r;
    r.reader = read_log_memory(bytes, format, "cut");
    r.frames = read_all(*r.reader, &r.positions);
    return r;
}

std::map<std::string, std::size_t> frames_per_bus(const Read& r) {
    std::map<std::string, std::size_t> n;
    for (const auto& f : r.frames) ++n[r.reader->bus_names().at(f.bus)];
    return n;
}

TEST(LogFormat, IsToldByContentNotByName) {
    EXPECT_EQ(detect_log_format(read_file(data_path("logs/vectorblf__test_CanMessage.blf"))),
              LogFormat::Blf);
    EXPECT_EQ(detect_log_format(read_file(data_path("logs/csselectronics__00000005-60FEB5A8.MF4"))),
              LogFormat::Mdf4);
    EXPECT_EQ(detect_log_format(read_file(data_path("logs/csselectronics__00000001-60B621D9.MF4"))),
              LogFormat::Mdf4);  // unfinalized: "UnFinMF "
    EXPECT_EQ(detect_log_format(read_file(data_path("logs/pythoncan__test_CanMessage_V2_1.trc"))),
              LogFormat::Trc);
    EXPECT_EQ(detect_log_format(read_file(data_path("logs/pythoncan__logfile.asc"))),
              LogFormat::Asc);
    EXPECT_EQ(detect_log_format("(1.0) can0 123#00\n"), LogFormat::Candump);
    // A BLF under a candump name is still read as BLF.
    fovea::testing::TempDir dir("formats");
    const auto renamed = dir.path() / "drive.log";
    std::filesystem::copy_file(data_path("logs/vectorblf__test_CanMessage.blf"), renamed);
    const Read r = read_path(renamed.string());
    ASSERT_TRUE(r.reader);
    EXPECT_EQ(r.reader->format(), LogFormat::Blf);
    EXPECT_EQ(r.frames.size(), 2u);
}

// The same PCAN-Explorer trace saved as TRC 1.1 / 1.3 and 2.0 / 2.1 (python-can 4.1
// reads 1.1 and 2.1 but not 1.3 and 2.0): the same frames.
TEST(TrcReader, ReadsVersions13And20LikeTheirSiblings) {
    const Read v11 = read_path(data_path("logs/pythoncan__test_CanMessage_V1_1.trc"));
    const Read v13 = read_path(data_path("logs/pythoncan__test_CanMessage_V1_3.trc"));
    const Read v20 = read_path(data_path("logs/pythoncan__test_CanMessage_V2_0_BUS1.trc"));
    const Read v21 = read_path(data_path("logs/pythoncan__test_CanMessage_V2_1.trc"));
    ASSERT_EQ(v11.frames.size(), 10u);
    EXPECT_EQ(frames_csv(*v13.reader, v13.frames), frames_csv(*v11.reader, v11.frames));
    EXPECT_EQ(frames_csv(*v20.reader, v20.frames), frames_csv(*v21.reader, v21.frames));
    EXPECT_EQ(frames_csv(*v21.reader, v21.frames), frames_csv(*v11.reader, v11.frames));
    for (const Read* r : {&v11, &v13, &v20, &v21})
        EXPECT_EQ(r->reader->stats().malformed, 0u) << r->reader->diagnostics().str();
}

// mdf2peak's TRC 2.1: 164 frames on buses 1 and 2, 36 DT, 64 FD and 64 FB, IDs 123 and
// 12345678, every DLC 0..15, data 12 34 56 78 90 AB CD EF repeated.
TEST(TrcReader, ReadsTheDocumentedContentOfAnMdf2peakTrace) {
    const Read r = read_path(data_path("logs/mdf4converters__multiple_CAN.trc"));
    ASSERT_EQ(r.frames.size(), 164u);
    EXPECT_EQ(r.reader->stats().malformed, 0u) << r.reader->diagnostics().str();
    std::size_t classic = 0, fd = 0, brs = 0;
    std::set<std::uint8_t> lengths;
    static constexpr std::uint8_t kPattern[] = {0x12, 0x34, 0x56, 0x78, 0x90, 0xAB, 0xCD, 0xEF};
    for (const auto& f : r.frames) {
        if (!f.fd()) ++classic;
        if (f.fd() && !(f.flags & CanFrame::kBrs)) ++fd;
        if (f.fd() && (f.flags & CanFrame::kBrs)) ++brs;
        lengths.insert(f.len);
        EXPECT_TRUE((f.id == 0x123 && !f.extended()) || (f.id == 0x12345678 && f.extended()));
        for (std::size_t i = 0; i < f.len; ++i) ASSERT_EQ(f.data[i], kPattern[i % 8]) << i;
    }
    EXPECT_EQ(classic, 36u);
    EXPECT_EQ(fd, 64u);
    EXPECT_EQ(brs, 64u);
    // Every DLC 0..15: the lengths 0..8, 12, 16, 20, 24, 32, 48, 64.
    EXPECT_EQ(lengths,
              (std::set<std::uint8_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64}));
    const auto buses = frames_per_bus(r);
    EXPECT_EQ(buses.size(), 2u);
    EXPECT_TRUE(buses.count("1") && buses.count("2"));
}

// CANedge recordings (PROVENANCE.md gives what each holds).
TEST(Mdf4Reader, ReadsAnUnfinalizedCanedgeFileWithVlsdData) {
    const Read r = read_path(data_path("logs/csselectronics__00000001-60B621D9.MF4"));
    ASSERT_EQ(r.frames.size(), 1815u);
    EXPECT_EQ(r.reader->stats().malformed, 0u) << r.reader->diagnostics().str();
    EXPECT_EQ(frames_per_bus(r), (std::map<std::string, std::size_t>{{"1", 1403}, {"2", 412}}));
    std::set<std::uint32_t> ids;
    for (const auto& f : r.frames) {
        EXPECT_TRUE(f.extended());
        EXPECT_FALSE(f.fd());
        ids.insert(f.id);
    }
    EXPECT_EQ(ids.size(), 16u);
    // Started 2021-06-01 (UTC); frames from 1.1 s to 187.2 s after the start.
    const std::int64_t day = 1622505600LL * 1'000'000'000;  // 2021-06-01T00:00:00Z
    EXPECT_GE(r.frames.front().t_ns, day);
    EXPECT_LT(r.frames.front().t_ns, day + 86'400'000'000'000LL);
    const auto [first, last] =
        std::minmax_element(r.frames.begin(), r.frames.end(),
                            [](const CanFrame& a, const CanFrame& b) { return a.t_ns < b.t_ns; });
    EXPECT_NEAR(static_cast<double>(last->t_ns - first->t_ns) / 1e9, 187.2 - 1.1, 0.1);
    EXPECT_TRUE(
        std::is_sorted(r.frames.begin(), r.frames.end(),
                       [](const CanFrame& a, const CanFrame& b) { return a.t_ns < b.t_ns; }));
}

TEST(Mdf4Reader, ReadsAFinalizedSortedCanedgeFile) {
    const Read r = read_path(data_path("logs/csselectronics__00000005-60FEB5A8.MF4"));
    ASSERT_EQ(r.frames.size(), 5477u);
    EXPECT_EQ(r.reader->stats().malformed, 0u) << r.reader->diagnostics().str();
    EXPECT_EQ(frames_per_bus(r), (std::map<std::string, std::size_t>{{"1", 631}, {"2", 4846}}));
    std::size_t obd = 0, proprietary = 0;
    for (const auto& f : r.frames) {
        if (r.reader->bus_names()[f.bus] != "1") {
            EXPECT_TRUE(f.id >= 1 && f.id <= 9 && !f.extended()) << f.id;
            continue;
        }
        if (f.id == 0x7E8 && !f.extended()) ++obd;
        if (f.id == 0x17F00010 && f.extended()) ++proprietary;
    }
    EXPECT_EQ(obd, 541u);
    EXPECT_EQ(proprietary, 90u);
}

TEST(Mdf4Reader, ReadsAnUnfinalizedFileWithVirtualChannelsAndManyGroups) {
    const Read r = read_path(data_path("logs/csselectronics__00000001-63BEF5CD.MF4"));
    ASSERT_EQ(r.frames.size(), 4024u);
    EXPECT_EQ(r.reader->stats().malformed, 0u) << r.reader->diagnostics().str();
    EXPECT_EQ(frames_per_bus(r), (std::map<std::string, std::size_t>{{"1", 1011}, {"2", 3013}}));
    for (const auto& f : r.frames) EXPECT_FALSE(f.extended());
    // Started 2023-01-11; 14.1 s to 184.7 s.
    const std::int64_t day = 1673395200LL * 1'000'000'000;  // 2023-01-11T00:00:00Z
    EXPECT_GE(r.frames.front().t_ns, day);
    EXPECT_LT(r.frames.front().t_ns, day + 86'400'000'000'000LL);
}

TEST(Mdf4Reader, ReadsDzBlocksLikeTheBlocksTheyDeflate) {
    const std::string original = read_file(data_path("logs/csselectronics__00000005-60FEB5A8.MF4"));
    const DeflatedMdf4 deflated(original);
    EXPECT_GE(deflated.deflated(), 2);  // the CAN_DataFrame's DT and its DataBytes' SD
    const Read plain = read_bytes(original, LogFormat::Mdf4);
    const Read dz = read_bytes(deflated.bytes(), LogFormat::Mdf4);
    ASSERT_EQ(plain.frames.size(), 5477u);
    EXPECT_EQ(dz.reader->stats().malformed, 0u) << dz.reader->diagnostics().str();
    EXPECT_EQ(frames_csv(*dz.reader, dz.frames), frames_csv(*plain.reader, plain.frames));
}

// A file cut off part way reads the frames before the cut and says where it stopped.
TEST(BinaryLogs, ACutBlfReadsUpToTheCutAndSaysWhere) {
    const std::string whole = read_file(data_path("logs/pythoncan__issue_1905.blf"));
    const Read full = read_bytes(whole, LogFormat::Blf);
    ASSERT_EQ(full.frames.size(), 22u);
    // Cut inside the (zlib) container: the objects the kept part inflates to are read.
    const Read cut = read_bytes(whole.substr(0, whole.size() * 2 / 3), LogFormat::Blf);
    EXPECT_GT(cut.frames.size(), 0u);
    EXPECT_LT(cut.frames.size(), 22u);
    EXPECT_EQ(frames_csv(*cut.reader, cut.frames),
              frames_csv(*full.reader, std::vector<CanFrame>(
                                           full.frames.begin(),
                                           full.frames.begin() +
                                               static_cast<std::ptrdiff_t>(cut.frames.size()))));
    ASSERT_GE(cut.reader->diagnostics().items().size(), 1u);
    const std::string message = cut.reader->diagnostics().items().back().str();
    EXPECT_EQ(message.rfind("cut:144: error: ", 0), 0u) << message;
    EXPECT_NE(message.find("ends inside"), std::string::npos) << message;
}

// Found by soak part b (damaged BLF): a container whose zlib data broke off left the stub
// of its last object, which the reader glued to the next container's first object, so a
// whole container lost a frame (or could have given a wrong one). The stub is dropped and
// counted now, and the next container reads whole.
TEST(BinaryLogs, AContainerWhoseDataBreaksOffCostsTheNextOneNothing) {
    const fovea::testing::TempDir dir("blf_broken_container");
    {
        auto writer = create_log_writer(dir / "two.blf", LogFormat::Blf, 0);
        ASSERT_TRUE(writer.has_value());
        for (std::uint32_t i = 0; i < 3000; ++i) {  // two containers: 2731 frames and 269
            CanFrame f{};
            f.t_ns = 1'000'000LL * (i + 1);
            f.id = i % 0x800;
            f.len = 8;
            for (int b = 0; b < 8; ++b) f.data[b] = static_cast<std::uint8_t>(i * 31 + b);
            ASSERT_TRUE((*writer)->write(f, "can0"));
        }
        ASSERT_TRUE((*writer)->finish());
    }
    const std::string whole = read_file(dir / "two.blf");
    const Read clean = read_bytes(whole, LogFormat::Blf);
    ASSERT_EQ(clean.frames.size(), 3000u);
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(whole.data());
    const std::size_t first = detail::load_u32(bytes + 4);  // after the file header
    const std::uint32_t first_size = detail::load_u32(bytes + first + 8);
    const std::size_t second = first + first_size + first_size % 4;
    ASSERT_EQ(whole.compare(second, 4, "LOBJ"), 0);
    const auto in_second = static_cast<std::size_t>(
        std::count(clean.positions.begin(), clean.positions.end(), std::uint64_t{second}));
    ASSERT_GT(in_second, 0u);
    // The first container keeps a third of its zlib data, its object shortened to match.
    constexpr std::uint32_t kHeaders = 32;  // object header and container header
    const std::uint32_t kept = kHeaders + (first_size - kHeaders) / 3;
    std::string damaged = whole.substr(0, first + kept);
    for (int b = 0; b < 4; ++b) damaged[first + 8 + b] = static_cast<char>(kept >> (8 * b));
    damaged.append(kept % 4, '\0');
    const std::size_t second_now = damaged.size();
    damaged += whole.substr(second);

    const Read r = read_bytes(damaged, LogFormat::Blf);
    ASSERT_GE(r.frames.size(), in_second);
    const std::size_t prefix = r.frames.size() - in_second;
    EXPECT_LT(prefix, 3000u - in_second);
    std::vector<CanFrame> expected(clean.frames.begin(),
                                   clean.frames.begin() + static_cast<std::ptrdiff_t>(prefix));
    expected.insert(expected.end(), clean.frames.end() - static_cast<std::ptrdiff_t>(in_second),
                    clean.frames.end());
    EXPECT_EQ(frames_csv(*r.reader, r.frames), frames_csv(*clean.reader, expected));
    EXPECT_EQ(std::count(r.positions.begin(), r.positions.end(), std::uint64_t{second_now}),
              static_cast<std::ptrdiff_t>(in_second));
    const std::string said = r.reader->diagnostics().str();
    EXPECT_NE(said.find("cut:" + std::to_string(first) + ": error: an object cut off where"),
              std::string::npos)
        << said;
}

// A container whose zlib data inflates whole but fails its Adler-32 check (RFC 1950
// 2.2) holds wrong bytes somewhere: none of its objects is delivered (a frame read from
// them could be one that never was on the bus); each is counted as malformed, the
// container is reported at its offset, and the next container reads whole.
TEST(BinaryLogs, AContainerWhoseChecksumFailsDeliversNoneOfItsObjects) {
    const fovea::testing::TempDir dir("blf_bad_checksum");
    {
        auto writer = create_log_writer(dir / "two.blf", LogFormat::Blf, 0);
        ASSERT_TRUE(writer.has_value());
        for (std::uint32_t i = 0; i < 3000; ++i) {  // two containers: 2731 frames and 269
            CanFrame f{};
            f.t_ns = 1'000'000LL * (i + 1);
            f.id = i % 0x800;
            f.len = 8;
            for (int b = 0; b < 8; ++b) f.data[b] = static_cast<std::uint8_t>(i * 7 + b);
            ASSERT_TRUE((*writer)->write(f, "can0"));
        }
        ASSERT_TRUE((*writer)->finish());
    }
    const std::string whole = read_file(dir / "two.blf");
    const Read clean = read_bytes(whole, LogFormat::Blf);
    ASSERT_EQ(clean.frames.size(), 3000u);
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(whole.data());
    const std::size_t first = detail::load_u32(bytes + 4);
    const std::uint32_t first_size = detail::load_u32(bytes + first + 8);
    const std::size_t second = first + first_size + first_size % 4;
    const auto in_second = static_cast<std::size_t>(
        std::count(clean.positions.begin(), clean.positions.end(), std::uint64_t{second}));
    ASSERT_GT(in_second, 0u);
    // The stream's last byte is its Adler-32's lowest: every byte still inflates.
    std::string damaged = whole;
    damaged[first + first_size - 1] ^= 0x01;

    const Read r = read_bytes(damaged, LogFormat::Blf);
    std::vector<CanFrame> expected(clean.frames.end() - static_cast<std::ptrdiff_t>(in_second),
                                   clean.frames.end());
    EXPECT_EQ(frames_csv(*r.reader, r.frames), frames_csv(*clean.reader, expected));
    EXPECT_EQ(r.reader->stats().malformed, 1 + (3000 - in_second));
    const std::string said = r.reader->diagnostics().str();
    EXPECT_NE(said.find("cut:" + std::to_string(first) +
                        ": error: the container's zlib checksum fails (its data is damaged): "
                        "its " +
                        std::to_string(3000 - in_second) + " objects are dropped"),
              std::string::npos)
        << said;
}

TEST(BinaryLogs, ACutMdf4ReadsUpToTheCutAndSaysWhere) {
    const std::string whole = read_file(data_path("logs/csselectronics__00000001-60B621D9.MF4"));
    const Read full = read_bytes(whole, LogFormat::Mdf4);
    ASSERT_EQ(full.frames.size(), 1815u);
    const Read cut = read_bytes(whole.substr(0, whole.size() - 5001), LogFormat::Mdf4);
    EXPECT_GT(cut.frames.size(), 1000u);
    EXPECT_LT(cut.frames.size(), 1815u);
    ASSERT_GE(cut.reader->diagnostics().items().size(), 1u);
    const auto& d = cut.reader->diagnostics().items().back();
    EXPECT_GT(d.offset, 0) << d.str();
    EXPECT_LE(d.offset, static_cast<std::int64_t>(whole.size() - 5001)) << d.str();
    EXPECT_EQ(d.level, models::Diagnostic::Level::Error) << d.str();
}

// `damaged`, the writer's `clean` file with data block `block` damaged (64 records a block),
// reads as `clean` but that block's records, with one malformed record, whose message
// (located "cut:OFFSET: error: ...") is `said`.
void expect_only_block_lost(const Read& clean, const std::string& damaged, std::size_t block,
                            const std::string& said) {
    std::vector<CanFrame> kept = clean.frames;
    kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(block * 64),
               kept.begin() + static_cast<std::ptrdiff_t>(block * 64 + 64));
    const Read r = read_bytes(damaged, LogFormat::Mdf4);
    EXPECT_EQ(frames_csv(*r.reader, r.frames), frames_csv(*clean.reader, kept));
    EXPECT_EQ(r.reader->stats().malformed, 1u);
    EXPECT_NE(r.reader->diagnostics().str().find(said), std::string::npos)
        << r.reader->diagnostics().str();
}

// A DZ block whose deflate data inflates whole but fails its Adler-32 check (RFC 1950
// section 2.2: the check is the last 4 bytes of the zlib stream) holds bytes that cannot
// be trusted: its records are lost, one malformed record at the block, and the DZ blocks
// after it in the list are read (found by the damaged_replay soak: they were read as right).
TEST(BinaryLogs, AnMdf4DzBlockFailingItsChecksumLosesOnlyItsRecords) {
    const std::string clean_bytes =
        test::written_mdf4("sorted-dz", data_path("logs/canboat__candumpSample3.txt"));
    const Read clean = read_bytes(clean_bytes, LogFormat::Mdf4);
    ASSERT_EQ(clean.frames.size(), 2368u);
    const auto dz = test::blocks_of(clean_bytes, "##DZ");
    ASSERT_EQ(dz.size(), 37u);  // 2368 records, 64 a block
    std::string damaged = clean_bytes;
    const std::uint64_t length =
        detail::load_u64(reinterpret_cast<const std::uint8_t*>(damaged.data() + dz[5] + 8));
    damaged[dz[5] + length - 1] ^= 0x40;  // in the Adler-32 check only

    expect_only_block_lost(clean, damaged, 5,
                           "cut:" + std::to_string(dz[5]) +
                               ": error: the DZ block's data inflates to 1472 bytes but fails "
                               "its Adler-32 check: they are lost (64 records)");
}

// One DT block of a DL list whose block id is damaged costs its own records, reported at
// its offset, not the whole data group (which said "a data list inside a data list").
TEST(BinaryLogs, AnMdf4DataListMemberWithADamagedIdLosesOnlyItsRecords) {
    const std::string clean_bytes =
        test::written_mdf4("sorted-dl", data_path("logs/canboat__candumpSample3.txt"));
    const Read clean = read_bytes(clean_bytes, LogFormat::Mdf4);
    ASSERT_EQ(clean.frames.size(), 2368u);
    const auto dt = test::blocks_of(clean_bytes, "##DT");
    ASSERT_EQ(dt.size(), 37u);
    std::string damaged = clean_bytes;
    damaged[dt[7] + 3] = 'H';  // ##DH: no block a data list may hold

    expect_only_block_lost(clean, damaged, 7,
                           "cut:" + std::to_string(dt[7]) +
                               ": error: expected a ##DT or ##DZ block of the data list at "
                               "offset " +
                               std::to_string(dt[7]) +
                               ", found ##DH: its 1472 bytes of data are lost (64 records)");
}

// The same in an unsorted data group (record IDs, DataBytes in SD blocks): the records
// after the lost block are read from the block after it.
TEST(BinaryLogs, AnUnsortedMdf4DataListMemberWithADamagedIdLosesOnlyItsRecords) {
    const std::string clean_bytes =
        test::written_mdf4("unsorted-sd-dl", data_path("logs/canboat__candumpSample3.txt"));
    const Read clean = read_bytes(clean_bytes, LogFormat::Mdf4);
    ASSERT_EQ(clean.frames.size(), 2368u);
    const auto dt = test::blocks_of(clean_bytes, "##DT");
    ASSERT_GE(dt.size(), 10u);
    std::string damaged = clean_bytes;
    damaged[dt[3] + 3] = 'H';
    expect_only_block_lost(clean, damaged, 3,
                           "cut:" + std::to_string(dt[3]) + ": error: expected a ##DT");
}

// Found by mdf4_fuzz: one byte (a channel group's record size, 9 -> 0 at offset 5616)
// made the reader loop forever on records that take no bytes.
TEST(BinaryLogs, AnMdf4GroupOfZeroByteRecordsIsAnErrorNotAHang) {
    std::string bytes = read_file(data_path("logs/csselectronics__00000005-60FEB5A8.MF4"));
    ASSERT_EQ(bytes[5616], 9);
    bytes[5616] = 0;
    const Read r = read_bytes(bytes, LogFormat::Mdf4);
    const std::string said = r.reader->diagnostics().str();
    EXPECT_NE(said.find("has records of 0 bytes and no record ID"), std::string::npos) << said;
}

// Found by mdf4_fuzz from the small seeds: a TX block of no text (its length 24, the
// header only) passed memchr a null pointer (undefined behaviour; UBSan stops there).
TEST(BinaryLogs, AnEmptyMdf4TextBlockIsAnEmptyName) {
    std::string bytes = read_file(data_path("logs/csselectronics__00000001-60B621D9.MF4"));
    ASSERT_EQ(bytes.substr(168, 4), "##TX");  // the time channel's name, "Timestamp"
    ASSERT_EQ(bytes[176], 34);
    bytes[176] = 24;
    const Read r = read_bytes(bytes, LogFormat::Mdf4);
    // The time channel is found by its type, not its name: every frame is still read.
    EXPECT_EQ(r.frames.size(), 1815u) << r.reader->diagnostics().str();
}

// Found by mdf4_fuzz from the small seeds: a channel group's record size of about 4 GB
// (cg_data_bytes 0xFFFFFA00) in a 3 KB file made the reader allocate a 4 GB record (out
// of memory under the fuzzer, 8 s and 4 GB for `fovea decode`). A record longer than the
// data left is a cut record now, found before anything is allocated.
TEST(BinaryLogs, AnMdf4RecordLongerThanTheDataIsACutNotAnAllocation) {
    std::string bytes = read_file(data_path("logs/csselectronics__00000005-60FEB5A8.MF4"));
    const std::size_t data_bytes = 5416 + 24 + 6 * 8 + 24;  // the CAN_DataFrame CG's
    ASSERT_EQ(bytes.substr(5416, 4), "##CG");
    ASSERT_EQ(bytes[data_bytes], 22);
    const char huge[4] = {'\x00', '\xFA', '\xFF', '\xFF'};
    bytes.replace(data_bytes, 4, huge, 4);
    const Read r = read_bytes(bytes, LogFormat::Mdf4);
    EXPECT_TRUE(r.frames.empty());
    const std::string said = r.reader->diagnostics().str();
    EXPECT_NE(said.find("of its 4294965760 bytes are there"), std::string::npos) << said;
}

// Found by mdf4_fuzz from the small seeds: cg_data_bytes 0xFFFFFFF0 and cg_inval_bytes
// 0x20 summed to 16 in 32 bits, so fields checked against the data bytes read past a
// 16-byte record (a heap overflow under ASan, garbage frames without it).
TEST(BinaryLogs, AnMdf4RecordSizeThatWrapsIsNoShortRecord) {
    std::string bytes = read_file(data_path("logs/csselectronics__00000005-60FEB5A8.MF4"));
    const std::size_t data_bytes = 5416 + 24 + 6 * 8 + 24;  // the CAN_DataFrame CG's
    ASSERT_EQ(bytes.substr(5416, 4), "##CG");
    const char sizes[8] = {'\xF0', '\xFF', '\xFF', '\xFF', '\x20', 0, 0, 0};
    bytes.replace(data_bytes, 8, sizes, 8);
    const Read r = read_bytes(bytes, LogFormat::Mdf4);
    EXPECT_TRUE(r.frames.empty());
    const std::string said = r.reader->diagnostics().str();
    EXPECT_NE(said.find("of its 4294967295 bytes are there"), std::string::npos) << said;
}

// Found by mdf4_fuzz from the small seeds: a DT block's length of 2^64 - 140 wrapped the
// end-of-file check (data + length), so the block seemed whole and the stream endless
// (a VLSD search seeking through it never ended). It is a cut block now.
TEST(BinaryLogs, AnMdf4DataBlockLengthNear2To64IsACutBlock) {
    std::string file(256, '\0');  // data at 280: 280 + 2^64 - 164 wraps to 116
    file += "##DT";
    file.append(4, '\0');
    const char length[8] = {'\x74', '\xFF', '\xFF', '\xFF', '\xFF', '\xFF', '\xFF', '\xFF'};
    file.append(length, 8);
    file.append(8, '\0');   // no links
    file.append(100, 'x');  // the data there is
    detail::ByteSource bytes(file);
    auto stream = detail::mdf4::DataStream::open(bytes, "cut", 256, "DT");
    ASSERT_TRUE(stream);
    EXPECT_EQ(stream->size(), 100u);
    const auto problem = stream->take_problem();
    ASSERT_TRUE(problem);
    EXPECT_NE(problem->message.find("but the file ends after 100 of them"), std::string::npos)
        << problem->message;
}

TEST(BinaryLogs, GarbageAndMislabelledFilesAreLocatedErrors) {
    // BLF signature, then garbage.
    std::string garbage = "LOGG";
    for (int i = 0; i < 4000; ++i) garbage += static_cast<char>((i * 7919) % 251);
    const Read blf = read_bytes(garbage, LogFormat::Blf);
    EXPECT_TRUE(blf.frames.empty());
    ASSERT_FALSE(blf.reader->diagnostics().items().empty());
    EXPECT_GE(blf.reader->diagnostics().items()[0].offset, 0);
    // An ASC file read as MDF4.
    const Read mdf =
        read_bytes(read_file(data_path("logs/pythoncan__logfile.asc")), LogFormat::Mdf4);
    EXPECT_TRUE(mdf.frames.empty());
    ASSERT_FALSE(mdf.reader->diagnostics().items().empty());
    EXPECT_EQ(mdf.reader->diagnostics().items()[0].str().rfind("cut:0: error: ", 0), 0u)
        << mdf.reader->diagnostics().str();
    // A TRC cut inside a data byte list: the line is located.
    std::string trc = read_file(data_path("logs/pythoncan__test_CanMessage_V2_1.trc"));
    trc.resize(trc.rfind(" 00 00") + 3);
    const Read cut = read_bytes(trc, LogFormat::Trc);
    EXPECT_EQ(cut.frames.size(), 9u);
    ASSERT_EQ(cut.reader->stats().malformed, 1u);
    EXPECT_EQ(cut.reader->diagnostics().items()[0].str().rfind("cut:", 0), 0u);
    EXPECT_GT(cut.reader->diagnostics().items()[0].line, 0);
}

}  // namespace
}  // namespace fovea::adapters::can
