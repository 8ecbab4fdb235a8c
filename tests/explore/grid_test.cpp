#include "instruments/explore/grid.h"

#include <cmath>

#include <gtest/gtest.h>

#include "instruments/explore/intervals.h"
#include "instruments/explore/item_table.h"
#include "tests/explore/test_table.h"

namespace fovea::instruments::explore {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// A at 50 ms (1) and 250 ms (2), B at 120 ms (10), data until 400 ms, on a 100 ms grid.
GridData two_signals() {
    GridResampler r({{"A", "V"}, {"B", "rpm"}}, 100 * kMs);
    r.add(0, 50 * kMs, 1.0);
    r.add(1, 120 * kMs, 10.0);
    r.add(0, 250 * kMs, 2.0);
    return r.finish(400 * kMs);
}

TEST(Grid, StartsAtTheFirstWholePeriodAfterTheFirstSample) {
    const GridData g = two_signals();
    EXPECT_EQ(g.origin_ns, 100 * kMs);
    ASSERT_EQ(g.count, 4u);  // 100, 200, 300, 400 ms: the end is a grid time
    EXPECT_EQ(g.time(3), 400 * kMs);
}

TEST(Grid, ValueIsTheLastSampleAtOrBeforeTheGridTime) {
    const GridData g = two_signals();
    EXPECT_EQ(g.columns[0].values, (std::vector<double>{1, 1, 2, 2}));
    EXPECT_EQ(g.columns[0].first, 0u);
    // B's first sample (120 ms) is after the first grid time.
    EXPECT_EQ(g.columns[1].first, 1u);
    EXPECT_TRUE(std::isnan(g.columns[1].values[0]));
    EXPECT_EQ(g.columns[1].values[1], 10.0);
    EXPECT_EQ(g.columns[1].unit, "rpm");
}

TEST(Grid, SampleExactlyAtAGridTimeCounts) {
    GridResampler r({{"A", ""}}, 100 * kMs);
    r.add(0, 100 * kMs, 1.0);
    r.add(0, 200 * kMs, 2.0);  // at the grid time 200 ms: its value there
    r.add(0, 299 * kMs, 3.0);
    const GridData g = r.finish(300 * kMs);
    EXPECT_EQ(g.origin_ns, 100 * kMs);
    EXPECT_EQ(g.columns[0].values, (std::vector<double>{1, 2, 3}));
}

TEST(Grid, AdvanceWithoutSamplesRepeatsTheLastValue) {
    GridResampler r({{"A", ""}}, 100 * kMs);
    r.add(0, 0, 7.0);
    r.advance(301 * kMs);
    EXPECT_EQ(r.grid_times(), 4u);  // 0, 100, 200, 300 ms are final
    const GridData g = r.finish(300 * kMs);
    EXPECT_EQ(g.columns[0].values, (std::vector<double>{7, 7, 7, 7}));
}

TEST(Grid, SignalWithoutSamplesHasNoItems) {
    GridResampler r({{"A", ""}, {"never", ""}}, 100 * kMs);
    r.add(0, 0, 1.0);
    auto g = std::make_shared<GridData>(r.finish(500 * kMs));
    EXPECT_EQ(g->columns[1].first, g->count);
    const auto t = ItemTable::select(g, {"A", "never"});
    ASSERT_TRUE(t.has_value());
    EXPECT_EQ(t->size(), 0u);
    EXPECT_TRUE(t->range(1).empty());
}

TEST(Items, BeginWhereEveryChosenSignalHasAValue) {
    auto g = std::make_shared<GridData>(two_signals());
    const auto both = ItemTable::select(g, {"A", "B"});
    ASSERT_TRUE(both.has_value());
    ASSERT_EQ(both->size(), 3u);  // 200, 300, 400 ms: B has no value at 100 ms
    EXPECT_EQ(both->time(0), 200 * kMs);
    EXPECT_EQ(both->column(0)[0], 1.0);
    EXPECT_EQ(both->column(1)[0], 10.0);
    EXPECT_EQ(both->range(0).min, 1.0);
    EXPECT_EQ(both->range(0).max, 2.0);
    const auto a = ItemTable::select(g, {"A"});
    ASSERT_TRUE(a.has_value());
    EXPECT_EQ(a->size(), 4u);
    EXPECT_EQ(a->time(0), 100 * kMs);
}

TEST(Items, UnknownSignalIsNamed) {
    auto g = std::make_shared<GridData>(two_signals());
    const auto t = ItemTable::select(g, {"A", "C"});
    ASSERT_FALSE(t.has_value());
    EXPECT_EQ(t.error(), "no signal 'C' in the data");
}

TEST(Items, ItemAtIsTheLastGridTimeAtOrBefore) {
    auto g = std::make_shared<GridData>(two_signals());
    const auto t = *ItemTable::select(g, {"A", "B"});
    EXPECT_FALSE(t.item_at(199 * kMs).has_value());
    EXPECT_EQ(t.item_at(200 * kMs), 0u);
    EXPECT_EQ(t.item_at(299 * kMs), 0u);
    EXPECT_EQ(t.item_at(300 * kMs), 1u);
    EXPECT_EQ(t.item_at(10'000 * kMs), 2u);
}

TEST(Intervals, AreRunsOfItemsWithDoiAboveZero) {
    const ItemTable t = testing::make_table({{"S", {0, 0, 0, 0, 0, 0, 0, 0}}});
    const std::vector<float> doi{0, 0.5f, 1, 0, 0, 0.25f, 0, 0.75f};
    const auto iv = focused_intervals(t, doi);
    ASSERT_EQ(iv.size(), 3u);
    EXPECT_EQ(iv[0], (FocusedInterval{100 * kMs, 200 * kMs, 1.0f, 1, 2}));
    EXPECT_EQ(iv[1], (FocusedInterval{500 * kMs, 500 * kMs, 0.25f, 5, 5}));
    EXPECT_EQ(iv[2], (FocusedInterval{700 * kMs, 700 * kMs, 0.75f, 7, 7}));
}

TEST(Intervals, JumpsGoToTheNextAndPreviousStart) {
    const ItemTable t = testing::make_table({{"S", {0, 0, 0, 0, 0, 0, 0, 0}}});
    const std::vector<float> doi{0, 0.5f, 1, 0, 0, 0.25f, 0, 0.75f};
    const auto iv = focused_intervals(t, doi);
    const std::int64_t grace = 10 * kMs;
    EXPECT_EQ(next_interval_start(iv, 0, grace), 100 * kMs);
    // From an interval's start the jump goes on to the next one.
    EXPECT_EQ(next_interval_start(iv, 100 * kMs, grace), 500 * kMs);
    EXPECT_EQ(next_interval_start(iv, 500 * kMs, grace), 700 * kMs);
    EXPECT_FALSE(next_interval_start(iv, 700 * kMs, grace).has_value());
    EXPECT_EQ(previous_interval_start(iv, 700 * kMs, grace), 500 * kMs);
    EXPECT_EQ(previous_interval_start(iv, 550 * kMs, grace), 500 * kMs);
    EXPECT_EQ(previous_interval_start(iv, 505 * kMs, grace), 100 * kMs);
    EXPECT_FALSE(previous_interval_start(iv, 100 * kMs, grace).has_value());
    // Inside: from the first item to one grid period after the last.
    EXPECT_EQ(interval_at(iv, 100 * kMs, 150 * kMs), 0u);
    EXPECT_EQ(interval_at(iv, 100 * kMs, 299 * kMs), 0u);
    EXPECT_FALSE(interval_at(iv, 100 * kMs, 300 * kMs).has_value());
    EXPECT_EQ(interval_at(iv, 100 * kMs, 750 * kMs), 2u);
    EXPECT_FALSE(interval_at(iv, 100 * kMs, 50 * kMs).has_value());
}

}  // namespace
}  // namespace fovea::instruments::explore
