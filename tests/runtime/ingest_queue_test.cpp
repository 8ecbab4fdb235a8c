#include "runtime/ingest_queue.h"

#include <gtest/gtest.h>

#include <thread>

#include "tests/support/resident_memory.h"

namespace fovea::runtime {
namespace {

using models::Sample;
using namespace std::chrono_literals;

std::vector<Sample> samples(std::size_t n, std::int64_t t0 = 0) {
    std::vector<Sample> v;
    for (std::size_t i = 0; i < n; ++i)
        v.push_back({t0 + static_cast<std::int64_t>(i), 0.0, 0, {}});
    return v;
}

// A live session's queue holds its memory from the start (models::HistoryPolicy::resident):
// a batch as large as the queue then costs no more; a lazy queue grows with it.
TEST(IngestQueue, AResidentQueueHoldsItsBufferFromTheStart) {
    constexpr std::size_t kCapacity = std::size_t{1} << 18;
    constexpr long long kBytes = kCapacity * sizeof(Sample);
    const auto big = samples(kCapacity);
    for (const bool resident : {true, false}) {
        const long long before = testing::resident_bytes();
        IngestQueue q(kCapacity, resident);
        const long long built = testing::resident_bytes();
        EXPECT_EQ(q.offer(big), kCapacity);
        const long long filled = testing::resident_bytes();
        if (resident) {
            EXPECT_GE(built - before, kBytes * 9 / 10);
            EXPECT_LT(filled - built, kBytes / 100);
        } else {
            EXPECT_LT(built - before, kBytes / 10);
            EXPECT_GE(filled - built, kBytes * 9 / 10);
        }
    }
}

TEST(IngestQueue, OfferCountsOverflowAsDropped) {
    IngestQueue q(10);
    EXPECT_EQ(q.offer(samples(7)), 7u);
    EXPECT_EQ(q.offer(samples(7)), 3u);
    const auto s = q.stats();
    EXPECT_EQ(s.accepted, 10u);
    EXPECT_EQ(s.dropped, 4u);
    EXPECT_EQ(s.high_water, 10u);
    std::vector<Sample> out;
    ASSERT_TRUE(q.drain(out, 0ns));
    EXPECT_EQ(out.size(), 10u);
    EXPECT_EQ(out[9].t_ns, 2);  // the second batch's first three, in order
}

TEST(IngestQueue, PushWaitsForSpaceAndLosesNothing) {
    IngestQueue q(16);
    std::thread producer([&] { EXPECT_TRUE(q.push(samples(1000))); });
    std::vector<Sample> out, all;
    while (all.size() < 1000)
        if (q.drain(out, 10ms)) all.insert(all.end(), out.begin(), out.end());
    producer.join();
    ASSERT_EQ(all.size(), 1000u);
    for (std::size_t i = 0; i < all.size(); ++i)
        EXPECT_EQ(all[i].t_ns, static_cast<std::int64_t>(i));
    EXPECT_EQ(q.stats().dropped, 0u);
}

TEST(IngestQueue, CloseRefusesNewSamplesButKeepsAccepted) {
    IngestQueue q(16);
    q.offer(samples(5));
    q.close();
    EXPECT_EQ(q.offer(samples(3)), 0u);
    EXPECT_FALSE(q.push(samples(2)));
    EXPECT_EQ(q.stats().dropped, 5u);
    std::vector<Sample> out;
    ASSERT_TRUE(q.drain(out, 0ns));
    EXPECT_EQ(out.size(), 5u);
}

TEST(IngestQueue, CloseWakesABlockedProducer) {
    IngestQueue q(4);
    q.offer(samples(4));
    std::thread producer([&] { EXPECT_FALSE(q.push(samples(3))); });
    std::this_thread::sleep_for(20ms);
    q.close();
    producer.join();
    EXPECT_EQ(q.stats().dropped, 3u);
}

}  // namespace
}  // namespace fovea::runtime
