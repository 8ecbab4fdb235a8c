// The store-and-forward buffer on real files: order, acknowledgement, a restart, a torn
// tail after a crash, and an overflow of a tiny buffer.
#include "adapters/sparkplug/disk_buffer.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "tests/support/files.h"

namespace fovea::adapters::sparkplug {
namespace {

std::string payload_of(int i) {
    return "payload " + std::to_string(i) + std::string(static_cast<std::size_t>(i % 7) * 10, 'x');
}

RecordSpan span_of(int i) {
    return {.samples = static_cast<std::uint32_t>(i + 1),
            .first_ns = i * 1'000'000'000LL,
            .last_ns = i * 1'000'000'000LL + 500};
}

std::unique_ptr<DiskBuffer> open_buffer(const std::filesystem::path& dir,
                                        std::uint64_t capacity = 1u << 20) {
    auto b = DiskBuffer::open({.dir = dir, .capacity_bytes = capacity});
    EXPECT_TRUE(b) << b.error();
    return b ? std::move(*b) : nullptr;
}

void fill(DiskBuffer& b, int from, int to) {
    for (int i = from; i < to; ++i) {
        auto lost = b.append(payload_of(i), span_of(i));
        ASSERT_TRUE(lost) << lost.error();
        EXPECT_EQ(lost->messages, 0u);
    }
}

std::vector<BufferedRecord> take_all(DiskBuffer& b) {
    std::vector<BufferedRecord> out;
    while (true) {
        auto r = b.next();
        EXPECT_TRUE(r) << r.error();
        if (!r || !*r) return out;
        out.push_back(std::move(**r));
    }
}

TEST(DiskBuffer, HandsOutOldestFirstAndForgetsWhatIsAcknowledged) {
    testing::TempDir dir("buffer");
    auto b = open_buffer(dir.path(), 64 * 1024);  // 8 kB segments: several of them
    fill(*b, 0, 300);
    auto all = take_all(*b);
    ASSERT_EQ(all.size(), 300u);
    for (int i = 0; i < 300; ++i) {
        EXPECT_EQ(all[i].payload, payload_of(i));
        EXPECT_EQ(all[i].span.samples, span_of(i).samples);
    }
    EXPECT_EQ(b->stats().waiting_messages, 300u);
    // Acknowledged out of order: the front moves only over a whole run.
    b->acknowledge(all[1].id);
    b->acknowledge(all[0].id);
    b->acknowledge(all[0].id);  // a second PUBACK changes nothing
    EXPECT_EQ(b->stats().waiting_messages, 298u);
    // A lost connection: the rest again, without the ones acknowledged.
    b->acknowledge(all[5].id);
    b->rewind();
    auto again = take_all(*b);
    ASSERT_EQ(again.size(), 297u);
    EXPECT_EQ(again[0].payload, payload_of(2));
    EXPECT_EQ(again[3].payload, payload_of(6));
    for (const auto& r : again) b->acknowledge(r.id);
    EXPECT_TRUE(b->empty());
    // Only the segment being written is left.
    int segments = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path()))
        segments += e.path().extension() == ".seg";
    EXPECT_EQ(segments, 1);
}

TEST(DiskBuffer, WhatWasNotAcknowledgedSurvivesARestart) {
    testing::TempDir dir("buffer");
    {
        auto b = open_buffer(dir.path(), 64 * 1024);
        fill(*b, 0, 200);
        auto first = take_all(*b);
        for (int i = 0; i < 120; ++i) b->acknowledge(first[i].id);
    }
    auto b = open_buffer(dir.path(), 64 * 1024);
    EXPECT_EQ(b->stats().recovered_messages, 80u);
    EXPECT_EQ(b->stats().torn_records, 0u);
    auto rest = take_all(*b);
    ASSERT_EQ(rest.size(), 80u);
    for (int i = 0; i < 80; ++i) EXPECT_EQ(rest[i].payload, payload_of(120 + i));
    // Appending goes on after what was there.
    fill(*b, 200, 210);
    auto more = take_all(*b);
    ASSERT_EQ(more.size(), 10u);
    EXPECT_EQ(more[9].payload, payload_of(209));
}

TEST(DiskBuffer, ATornTailIsCutAtTheNextOpenAndCounted) {
    testing::TempDir dir("buffer");
    std::filesystem::path tail;
    {
        auto b = open_buffer(dir.path());
        fill(*b, 0, 50);
    }
    for (const auto& e : std::filesystem::directory_iterator(dir.path()))
        if (e.path().extension() == ".seg") tail = e.path();
    const auto whole = std::filesystem::file_size(tail);
    // A write that stopped half way: the header and part of a payload.
    {
        std::ofstream out(tail, std::ios::binary | std::ios::app);
        const char torn[] = {40, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
        out.write(torn, sizeof torn);
    }
    auto b = open_buffer(dir.path());
    EXPECT_EQ(b->stats().torn_records, 1u);
    EXPECT_EQ(b->stats().torn_bytes, 13u);
    EXPECT_EQ(std::filesystem::file_size(tail), whole);
    EXPECT_EQ(take_all(*b).size(), 50u);
    // A flipped byte inside the last record: its CRC fails, it is cut too.
    b.reset();
    {
        std::fstream f(tail, std::ios::binary | std::ios::in | std::ios::out);
        f.seekp(static_cast<std::streamoff>(whole - 3));
        f.put('!');
    }
    b = open_buffer(dir.path());
    EXPECT_EQ(b->stats().torn_records, 1u);
    EXPECT_EQ(take_all(*b).size(), 49u);
}

TEST(DiskBuffer, AFullBufferDropsItsOldestSegmentAndCountsWhatWasLost) {
    testing::TempDir dir("buffer");
    auto b = open_buffer(dir.path(), 64 * 1024);
    std::uint64_t lost_messages = 0, lost_samples = 0;
    std::int64_t first_lost = -1;
    for (int i = 0; i < 2000; ++i) {
        auto lost = b->append(payload_of(i), span_of(i));
        ASSERT_TRUE(lost) << lost.error();
        if (lost->messages && first_lost < 0) first_lost = lost->first_ns;
        lost_messages += lost->messages;
        lost_samples += lost->samples;
    }
    const auto s = b->stats();
    EXPECT_LE(s.bytes, 64u * 1024);
    EXPECT_GT(lost_messages, 0u);
    EXPECT_EQ(s.overflow_messages, lost_messages);
    EXPECT_EQ(s.overflow_samples, lost_samples);
    EXPECT_EQ(first_lost, 0);  // the oldest went first
    EXPECT_EQ(s.waiting_messages + lost_messages, 2000u);
    // What is left is the newest, in order, and adds up.
    auto left = take_all(*b);
    ASSERT_EQ(left.size(), s.waiting_messages);
    EXPECT_EQ(left.back().payload, payload_of(1999));
    std::uint64_t samples = 0;
    for (const auto& r : left) samples += r.span.samples;
    EXPECT_EQ(samples + lost_samples, 2000u * 2001u / 2);
}

TEST(DiskBuffer, TheCursorIsWrittenInBatchesAndACrashSendsOnlyABoundedTailAgain) {
    testing::TempDir dir("buffer");
    std::filesystem::path at_crash = dir.path() / "cursor.at_crash";
    {
        // A long sync interval: only the record count moves the cursor file.
        auto b = DiskBuffer::open(
            {.dir = dir.path(), .sync_ns = 3'600'000'000'000, .cursor_records = 64});
        ASSERT_TRUE(b) << b.error();
        fill(**b, 0, 1000);
        const auto all = take_all(**b);
        ASSERT_EQ(all.size(), 1000u);
        for (int i = 0; i < 900; ++i) (*b)->acknowledge(all[i].id);
        // One write for the first PUBACK (none before), then one per 64.
        EXPECT_LE((*b)->stats().cursor_writes, 1u + 900u / 64u);
        EXPECT_GE((*b)->stats().cursor_writes, 900u / 64u);
        // What a kill -9 now would leave on disk.
        std::filesystem::copy_file(dir.path() / "cursor", at_crash);
    }
    // A clean close wrote the exact cursor: the 100 not acknowledged wait.
    auto clean = open_buffer(dir.path());
    EXPECT_EQ(clean->stats().recovered_messages, 100u);
    clean.reset();
    // After a crash, at most 64 acknowledged records more are sent again, never fewer.
    std::filesystem::copy_file(at_crash, dir.path() / "cursor",
                               std::filesystem::copy_options::overwrite_existing);
    auto crashed = open_buffer(dir.path());
    EXPECT_GE(crashed->stats().recovered_messages, 100u);
    EXPECT_LE(crashed->stats().recovered_messages, 100u + 64u);
    const auto left = take_all(*crashed);
    ASSERT_FALSE(left.empty());
    EXPECT_EQ(left.back().payload, payload_of(999));
}

TEST(DiskBuffer, AFolderThatCannotBeMadeIsAnError) {
    testing::TempDir dir("buffer");
    std::ofstream(dir.path() / "file") << "x";
    auto b = DiskBuffer::open({.dir = dir.path() / "file" / "sub"});
    ASSERT_FALSE(b);
    EXPECT_NE(b.error().find("file/sub"), std::string::npos) << b.error();
}

}  // namespace
}  // namespace fovea::adapters::sparkplug
