#include "models/ring.h"

#include <gtest/gtest.h>

#include "models/sample.h"

namespace fovea::models {
namespace {

Sample at(std::int64_t t, double v = 0) {
    return {t, v, 0, Quality::good()};
}

TEST(Ring, CapacityRoundsUpToPowerOfTwo) {
    EXPECT_EQ(Ring<Sample>(1000).capacity(), 1024u);
    EXPECT_EQ(Ring<Sample>(1024).capacity(), 1024u);
    EXPECT_EQ(Ring<Sample>(0).capacity(), 2u);
}

TEST(Ring, EmptyRingHasNoLatestAndEmptyWindows) {
    Ring<Sample> ring(8);
    EXPECT_FALSE(ring.latest());
    std::vector<Sample> out{at(1)};
    const auto w = ring.read_window(0, 100, out);
    EXPECT_TRUE(out.empty());
    EXPECT_FALSE(w.truncated);
    EXPECT_EQ(ring.written(), 0u);
    EXPECT_EQ(ring.overwritten(), 0u);
}

TEST(Ring, LatestIsTheLastPush) {
    Ring<Sample> ring(4);
    for (int i = 0; i < 10; ++i) ring.push(at(i * 10, i));
    ASSERT_TRUE(ring.latest());
    EXPECT_EQ(ring.latest()->t_ns, 90);
    EXPECT_EQ(ring.latest()->value, 9);
}

TEST(Ring, WrapsAfterCapacityAndCountsOverwritten) {
    Ring<Sample> ring(8);
    for (int i = 0; i < 8; ++i) ring.push(at(i));
    EXPECT_EQ(ring.overwritten(), 0u);
    for (int i = 8; i < 21; ++i) ring.push(at(i));
    EXPECT_EQ(ring.written(), 21u);
    EXPECT_EQ(ring.overwritten(), 13u);
    std::vector<Sample> out;
    const auto first = ring.read(0, 100, out);
    EXPECT_EQ(first, 13u);  // the oldest entry still held
    ASSERT_EQ(out.size(), 8u);
    for (std::size_t k = 0; k < out.size(); ++k)
        EXPECT_EQ(out[k].t_ns, static_cast<std::int64_t>(13 + k));
}

TEST(Ring, WindowBoundariesAreInclusive) {
    Ring<Sample> ring(64);
    for (int i = 0; i < 50; ++i) ring.push(at(i * 10));
    std::vector<Sample> out;
    auto w = ring.read_window(100, 200, out);
    ASSERT_EQ(out.size(), 11u);
    EXPECT_EQ(out.front().t_ns, 100);
    EXPECT_EQ(out.back().t_ns, 200);
    EXPECT_EQ(w.first_index, 10u);
    EXPECT_FALSE(w.truncated);

    ring.read_window(101, 199, out);  // strictly inside: 110..190
    ASSERT_EQ(out.size(), 9u);
    EXPECT_EQ(out.front().t_ns, 110);
    EXPECT_EQ(out.back().t_ns, 190);

    ring.read_window(491, 1000, out);  // after the newest
    EXPECT_TRUE(out.empty());
    ring.read_window(490, 490, out);  // a single instant
    ASSERT_EQ(out.size(), 1u);
}

TEST(Ring, WindowKeepsEqualTimestamps) {
    Ring<Sample> ring(16);
    for (int i = 0; i < 3; ++i) ring.push(at(5, i));
    for (int i = 0; i < 3; ++i) ring.push(at(7, 10 + i));
    std::vector<Sample> out;
    ring.read_window(5, 5, out);
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out[0].value, 0);
    EXPECT_EQ(out[2].value, 2);
}

TEST(Ring, WindowOlderThanHistoryIsTruncated) {
    Ring<Sample> ring(8);
    for (int i = 0; i < 20; ++i) ring.push(at(i * 10));  // holds 120..190
    std::vector<Sample> out;
    auto w = ring.read_window(50, 150, out);
    EXPECT_TRUE(w.truncated);
    ASSERT_EQ(out.size(), 4u);
    EXPECT_EQ(out.front().t_ns, 120);
    EXPECT_EQ(w.first_index, 12u);

    w = ring.read_window(120, 150, out);  // starts exactly at the oldest held: nothing lost
    EXPECT_FALSE(w.truncated);
    w = ring.read_window(0, 20, out);  // entirely lost
    EXPECT_TRUE(out.empty());
    EXPECT_TRUE(w.truncated);
}

TEST(Ring, ReadByIndexClipsToWhatIsHeld) {
    Ring<Sample> ring(8);
    for (int i = 0; i < 5; ++i) ring.push(at(i));
    std::vector<Sample> out;
    EXPECT_EQ(ring.read(3, 10, out), 3u);
    EXPECT_EQ(out.size(), 2u);
    EXPECT_EQ(ring.read(7, 10, out), 7u);
    EXPECT_TRUE(out.empty());
}

struct Wide {
    std::int64_t t_ns;
    double a, b, c;
};

TEST(Ring, HoldsAnyTimestampedTrivialType) {
    Ring<Wide> ring(4);
    ring.push({1, 2.0, 3.0, 4.0});
    const auto w = ring.latest();
    ASSERT_TRUE(w);
    EXPECT_EQ(w->c, 4.0);
}

}  // namespace
}  // namespace fovea::models
