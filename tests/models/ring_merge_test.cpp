// Ring::merge(): samples that arrived late go into the ring's past in time order,
// once, and readers that follow the ring by index can tell (merges()).

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "models/ring.h"
#include "models/sample.h"

namespace fovea::models {
namespace {

Sample at(std::int64_t t, double v = 0) {
    return {t, v, 0, Quality::good()};
}

std::vector<std::int64_t> times(const Ring<Sample>& ring) {
    std::vector<Sample> out;
    ring.read_window(INT64_MIN, INT64_MAX, out);
    std::vector<std::int64_t> t;
    for (const Sample& s : out) t.push_back(s.t_ns);
    return t;
}

TEST(RingMerge, InsertsIntoThePastInTimeOrder) {
    Ring<Sample> ring(16);
    for (std::int64_t t : {10, 20, 60, 70}) ring.push(at(t));
    const std::vector<Sample> late{at(30, 3), at(40, 4), at(50, 5)};
    std::vector<std::size_t> inserted;
    ring.merge(late, inserted);
    EXPECT_EQ(times(ring), (std::vector<std::int64_t>{10, 20, 30, 40, 50, 60, 70}));
    EXPECT_EQ(inserted.size(), 3u);
    EXPECT_EQ(ring.written(), 7u);
    EXPECT_EQ(ring.latest()->t_ns, 70);
    EXPECT_EQ(ring.merges(), 1u);
    std::vector<Sample> out;
    ring.read_window(40, 40, out);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].value, 4);
}

TEST(RingMerge, ATimeAlreadyHeldIsNotDuplicated) {
    Ring<Sample> ring(16);
    for (std::int64_t t : {10, 20, 30}) ring.push(at(t, 1));
    const std::vector<Sample> late{at(5), at(10, 9), at(15), at(15, 8), at(30, 9), at(40)};
    std::vector<std::size_t> inserted;
    ring.merge(late, inserted);
    EXPECT_EQ(times(ring), (std::vector<std::int64_t>{5, 10, 15, 20, 30, 40}));
    EXPECT_EQ(inserted, (std::vector<std::size_t>{0, 2, 5}));  // the first of the two at 15
    std::vector<Sample> out;
    ring.read_window(10, 10, out);
    EXPECT_EQ(out.at(0).value, 1);  // the one held stays
    // Everything held already: nothing changes, no merge is counted.
    inserted.clear();
    ring.merge(late, inserted);
    EXPECT_TRUE(inserted.empty());
    EXPECT_EQ(ring.merges(), 1u);
}

TEST(RingMerge, NewerThanEverythingAppends) {
    Ring<Sample> ring(8);
    ring.push(at(10));
    std::vector<std::size_t> inserted;
    ring.merge(std::vector<Sample>{at(20), at(30)}, inserted);
    EXPECT_EQ(times(ring), (std::vector<std::int64_t>{10, 20, 30}));
    Ring<Sample> empty(8);
    empty.merge(std::vector<Sample>{at(20), at(30)}, inserted);
    EXPECT_EQ(times(empty), (std::vector<std::int64_t>{20, 30}));
}

TEST(RingMerge, AWrappedRingKeepsItsNewestEntries) {
    Ring<Sample> ring(8);
    for (std::int64_t t = 1; t <= 10; ++t) ring.push(at(t * 10));  // holds 30..100
    std::vector<std::size_t> inserted;
    // 5 is older than all that is held: its place is gone. 35 and 45 go in and push the
    // two oldest out, as two pushes would.
    ring.merge(std::vector<Sample>{at(5), at(35), at(45)}, inserted);
    EXPECT_EQ(inserted.size(), 2u);
    const auto held = times(ring);
    ASSERT_EQ(held.size(), 8u);
    EXPECT_EQ(held, (std::vector<std::int64_t>{40, 45, 50, 60, 70, 80, 90, 100}));
    EXPECT_EQ(ring.overwritten(), 4u);
}

// One writer that pushes and merges, readers that copy windows meanwhile: every window
// is sorted and holds only what was written, and latest() is the newest entry.
TEST(RingMerge, ReadersSeeSortedWindowsWhileTheWriterMerges) {
    Ring<Sample> ring(512);
    std::atomic<bool> done{false};
    std::atomic<std::uint64_t> bad{0}, windows{0};
    auto reader = [&] {
        std::vector<Sample> out;
        while (!done.load(std::memory_order_acquire)) {
            ring.read_window(INT64_MIN, INT64_MAX, out);
            windows.fetch_add(1, std::memory_order_relaxed);
            for (std::size_t k = 1; k < out.size(); ++k)
                if (out[k].t_ns <= out[k - 1].t_ns ||
                    out[k].value != static_cast<double>(out[k].t_ns))
                    bad.fetch_add(1);
            if (auto last = ring.latest(); last && !out.empty() && last->t_ns < out.back().t_ns)
                bad.fetch_add(1);
        }
    };
    std::thread r1(reader), r2(reader);
    std::vector<Sample> late;
    std::vector<std::size_t> inserted;
    for (std::int64_t round = 0; round < 20'000; ++round) {
        // Live at even multiples of 4, late ones at the odd times behind them.
        const std::int64_t t = round * 8;
        ring.push({t, static_cast<double>(t), 0, Quality::good()});
        ring.push({t + 4, static_cast<double>(t + 4), 0, Quality::good()});
        late.clear();
        for (std::int64_t back : {t - 5, t - 3, t + 1})
            if (back >= 0) late.push_back({back, static_cast<double>(back), 0, Quality::good()});
        ring.merge(late, inserted);
    }
    while (windows.load() < 100) std::this_thread::yield();
    done.store(true, std::memory_order_release);
    r1.join();
    r2.join();
    EXPECT_EQ(bad.load(), 0u);
    EXPECT_GE(windows.load(), 100u);
}

}  // namespace
}  // namespace fovea::models
