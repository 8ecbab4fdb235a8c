#include "runtime/engine.h"

#include <gtest/gtest.h>

#include <random>
#include <thread>

#include <fmt/format.h>

#include "runtime/clock.h"
#include "runtime/engine_thread.h"

namespace fovea::runtime {
namespace {

using models::Quality;
using models::Sample;
using models::SignalId;

constexpr std::int64_t kMs = 1'000'000;

// Records every callback as text, so two runs can be compared exactly.
struct Recorder : EngineObserver {
    std::vector<std::string> events;
    void on_samples(std::span<const Sample> s) override {
        for (const auto& x : s) events.push_back(fmt_sample(x));
    }
    void on_staleness(SignalId id, std::int64_t t, bool stale) override {
        events.push_back(fmt::format("{} {} @{}", stale ? "stale" : "fresh", id, t));
    }
    void on_time(std::int64_t t) override { events.push_back(fmt::format("time {}", t)); }
    static std::string fmt_sample(const Sample& s) {
        return fmt::format("s {} @{} = {}", s.signal, s.t_ns, s.value);
    }
};

models::SignalRegistry two_signals() {
    models::SignalRegistry r;
    (void)r.add({.name = "fast", .expected_period_ns = 10 * kMs});
    (void)r.add({.name = "slow", .expected_period_ns = 100 * kMs});
    return r;
}

// A deterministic stream: `fast` every 10 ms, `slow` every 100 ms but silent 300-700 ms.
std::vector<Sample> stream() {
    std::vector<Sample> v;
    for (std::int64_t t = 0; t <= 1000 * kMs; t += 10 * kMs) {
        v.push_back({t, static_cast<double>(t / kMs), 0, Quality::good()});
        if (t % (100 * kMs) == 0 && (t < 300 * kMs || t > 700 * kMs))
            v.push_back({t, static_cast<double>(-t / kMs), 1, Quality::good()});
    }
    return v;
}

std::vector<std::string> run_in_batches(const std::vector<Sample>& input, std::size_t batch) {
    auto registry = two_signals();
    Engine engine(registry, EngineConfig{});
    Recorder rec;
    engine.add_observer(rec);
    for (std::size_t i = 0; i < input.size(); i += batch) {
        const std::size_t n = std::min(batch, input.size() - i);
        engine.sink().offer(std::span(input).subspan(i, n));
        engine.step(kDataDriven);
    }
    return rec.events;
}

TEST(Engine, SameInputGivesSameCallbacksWhateverTheBatching) {
    const auto input = stream();
    const auto one = run_in_batches(input, 1);
    EXPECT_EQ(one, run_in_batches(input, 7));
    EXPECT_EQ(one, run_in_batches(input, input.size()));
    EXPECT_EQ(one, run_in_batches(input, 1));
}

TEST(Engine, StaleIsStampedWhenTheUpdateWasDueAndClearsOnTheNextSample) {
    const auto events = run_in_batches(stream(), 13);
    // slow's last sample before the gap is at 200 ms; 3 periods later it is stale.
    const auto stale = std::find(events.begin(), events.end(), "stale 1 @500000000");
    ASSERT_NE(stale, events.end());
    const auto fresh = std::find(events.begin(), events.end(), "fresh 1 @800000000");
    ASSERT_NE(fresh, events.end());
    EXPECT_LT(stale, fresh);
    // The fresh event comes right before the sample that ended the gap.
    EXPECT_EQ(*(fresh + 1), Recorder::fmt_sample({800 * kMs, -800.0, 1, Quality::good()}));
    EXPECT_EQ(
        std::count_if(events.begin(), events.end(), [](auto& e) { return e.starts_with("stale"); }),
        1);
}

// A source stamping its samples years before the wall clock (a Sparkplug edge replaying
// 2023 data into a live control room) once made the engine tick through every 10 ms of
// the three years. An hour is ticked through; the rest is one check at the jump's end.
TEST(Engine, AJumpOfYearsInDataTimeTicksAnHourAndThenOnceAtItsEnd) {
    auto registry = two_signals();
    Engine engine(registry, EngineConfig{});
    struct Ticks : EngineObserver {
        std::int64_t count = 0, last = 0;
        std::vector<std::string> stale;
        void on_samples(std::span<const Sample>) override {}
        void on_staleness(SignalId id, std::int64_t t, bool is_stale) override {
            if (is_stale) stale.push_back(fmt::format("{} @{}", id, t));
        }
        void on_time(std::int64_t t) override { ++count, last = t; }
    } ticks;
    engine.add_observer(ticks);
    const std::vector<Sample> one = {{0, 1.0, 0, Quality::good()}, {0, 2.0, 1, Quality::good()}};
    engine.sink().offer(one);
    engine.step(kDataDriven);
    constexpr std::int64_t kThreeYears = 3LL * 365 * 24 * 3600 * 1'000'000'000;
    const std::int64_t wall_now = kThreeYears + 5 * kMs;
    engine.step(wall_now);
    EXPECT_EQ(engine.data_time(), wall_now);
    const std::int64_t hour_of_ticks = 3600'000 / 10;
    EXPECT_GE(ticks.count, hour_of_ticks);
    EXPECT_LE(ticks.count, hour_of_ticks + 3) << "the rest of the jump is one check";
    EXPECT_EQ(ticks.last, wall_now) << "the engine still reports the time it reached";
    // Both signals went stale within the hour, stamped when their update was due.
    EXPECT_EQ(ticks.stale, (std::vector<std::string>{"0 @30000000", "1 @300000000"}));
    // And it keeps ticking normally afterwards.
    const std::int64_t before = ticks.count;
    engine.step(wall_now + 100 * kMs);
    EXPECT_EQ(ticks.count - before, 11);
}

TEST(Engine, ModelHoldsEveryAcceptedSampleInOrder) {
    auto registry = two_signals();
    Engine engine(registry, EngineConfig{});
    const auto input = stream();
    engine.sink().offer(input);
    engine.step(kDataDriven);
    const auto& ring = engine.model().history(0);
    EXPECT_EQ(ring.written(), 101u);
    std::vector<Sample> out;
    ring.read_window(0, 1000 * kMs, out);
    ASSERT_EQ(out.size(), 101u);
    EXPECT_EQ(out[50].value, 500.0);
    EXPECT_EQ(engine.stats().appended, input.size());
    EXPECT_EQ(engine.data_time(), 1000 * kMs);
}

TEST(Engine, OutOfOrderAndUnknownSamplesAreCountedAndNotObserved) {
    auto registry = two_signals();
    Engine engine(registry, EngineConfig{});
    Recorder rec;
    engine.add_observer(rec);
    const std::vector<Sample> input{{10, 1, 0, {}}, {5, 2, 0, {}}, {20, 3, 9, {}}, {30, 4, 0, {}}};
    engine.sink().offer(input);
    engine.step(kDataDriven);
    const auto s = engine.stats();
    EXPECT_EQ(s.appended, 2u);
    EXPECT_EQ(s.out_of_order, 1u);
    EXPECT_EQ(s.unknown_signal, 1u);
    EXPECT_EQ(std::count_if(rec.events.begin(), rec.events.end(),
                            [](auto& e) { return e.starts_with("s "); }),
              2);
}

TEST(Engine, LiveTimeAdvancesWithoutData) {
    auto registry = two_signals();
    Engine engine(registry, EngineConfig{});
    Recorder rec;
    engine.add_observer(rec);
    engine.sink().offer(std::vector<Sample>{{0, 1, 0, {}}});
    engine.step(0);
    engine.step(100 * kMs);  // no data: `fast` (10 ms period) is overdue after 30 ms
    EXPECT_TRUE(engine.model().is_stale(0));
    EXPECT_NE(std::find(rec.events.begin(), rec.events.end(), "stale 0 @30000000"),
              rec.events.end());
    EXPECT_EQ(engine.model().current_quality(0), Quality::uncertain(models::QualityReason::Stale));
}

TEST(Engine, AClockThatCaughtUpWithTheDataIsReportedOnce) {
    // A replay paused exactly at a sample: the observers must hear that time has reached
    // it (the alarm engine publishes then), but only once however often the clock asks.
    auto registry = two_signals();
    Engine engine(registry, EngineConfig{});
    Recorder rec;
    engine.add_observer(rec);
    engine.sink().offer(std::vector<Sample>{{5 * kMs, 1, 0, {}}});
    engine.step(5 * kMs);
    engine.step(5 * kMs);
    engine.sink().offer(std::vector<Sample>{{7 * kMs, 2, 0, {}}});
    engine.step(7 * kMs);
    engine.step(7 * kMs);
    EXPECT_EQ(rec.events, (std::vector<std::string>{"s 0 @5000000 = 1", "time 5000000",
                                                    "s 0 @7000000 = 2", "time 7000000"}));
}

TEST(Engine, ADataTimeMarkMovesTimeOnWithoutBeingStored) {
    // A replay source paused at 45 ms promises that nothing up to it follows: the engine
    // runs what is due by then (staleness of `fast` at 30 ms, the 40 ms tick) and says
    // that time has reached 45 ms, once. An older mark changes nothing.
    auto registry = two_signals();
    Engine engine(registry, EngineConfig{});
    Recorder rec;
    engine.add_observer(rec);
    const std::vector<Sample> input{{0, 1, 0, {}},
                                    {45 * kMs, 0, models::kDataTimeMark, {}},
                                    {45 * kMs, 0, models::kDataTimeMark, {}},
                                    {20 * kMs, 0, models::kDataTimeMark, {}}};
    engine.sink().offer(input);
    engine.step(kDataDriven);
    EXPECT_EQ(rec.events, (std::vector<std::string>{"s 0 @0 = 1", "time 10000000", "time 20000000",
                                                    "stale 0 @30000000", "time 30000000",
                                                    "time 40000000", "time 45000000"}));
    EXPECT_EQ(engine.data_time(), 45 * kMs);
    EXPECT_EQ(engine.model().latest(0)->t_ns, 0) << "the mark is not a sample";
    EXPECT_EQ(engine.stats().appended, 1u);
    EXPECT_EQ(engine.stats().unknown_signal, 0u);
}

TEST(EngineThread, ShutdownLosesNothingThatWasAccepted) {
    models::SignalRegistry registry;
    for (int i = 0; i < 4; ++i) (void)registry.add({.name = fmt::format("p{}", i)});
    EngineConfig config;
    config.queue_capacity = 4096;  // small, so producers hit a full queue
    Engine engine(registry, config);
    ReplayClock clock(0, ReplayClock::kFullSpeed);
    EngineThread thread(engine, clock);
    thread.start();
    std::atomic<std::uint64_t> offered{0};
    std::vector<std::thread> producers;
    for (SignalId p = 0; p < 4; ++p)
        producers.emplace_back([&, p] {
            std::vector<Sample> batch;
            for (int b = 0; b < 200; ++b) {
                batch.clear();
                for (int i = 0; i < 100; ++i) batch.push_back({b * 100 + i, 0.0, p, {}});
                engine.sink().offer(batch);
                offered += batch.size();
            }
        });
    for (auto& t : producers) t.join();
    thread.stop();
    const auto s = engine.stats();
    EXPECT_EQ(s.ingest.accepted + s.ingest.dropped, offered.load());
    EXPECT_EQ(s.appended, s.ingest.accepted);
    std::uint64_t in_model = 0;
    for (SignalId p = 0; p < 4; ++p) in_model += engine.model().history(p).written();
    EXPECT_EQ(in_model, s.ingest.accepted);
}

}  // namespace
}  // namespace fovea::runtime
