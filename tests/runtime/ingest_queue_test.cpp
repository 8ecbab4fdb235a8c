#include "runtime/ingest_queue.h"

#include <gtest/gtest.h>

#include <thread>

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
