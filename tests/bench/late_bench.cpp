// Late samples (store and forward's backlog) into the histories' past, while live data
// has moved on: the engine merges each run of late samples once per signal, so a run
// costs its size plus the live entries newer than it. Peers in the same run: the same
// engine fed the backlog one sample per step (one merge, one move of the newer entries,
// per sample), and a sorted std::vector per signal with one insert per sample.
// Samples/s of late data; the live tail behind each insert is 1000 entries per signal.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "models/late_sample.h"
#include "runtime/clock.h"
#include "runtime/engine.h"
#include "tests/bench/bench.h"

namespace {

using fovea::models::Sample;
using fovea::models::SignalId;
namespace runtime = fovea::runtime;

constexpr SignalId kSignals = 64;
constexpr std::int64_t kBefore = 4000;  // live times per signal before the gap
constexpr std::int64_t kGap = 4000;     // times per signal that come late
constexpr std::int64_t kAfter = 1000;   // live times per signal after the gap (the tail)

fovea::models::SignalRegistry registry_of(SignalId n) {
    fovea::models::SignalRegistry r;
    for (SignalId i = 0; i < n; ++i)
        (void)r.add({.name = "s" + std::to_string(i), .expected_period_ns = 1'000'000});
    return r;
}

// Every signal's sample at time t, for t in [from, to).
std::vector<Sample> span_of(std::int64_t from, std::int64_t to, bool late) {
    std::vector<Sample> out;
    for (std::int64_t t = from; t < to; ++t)
        for (SignalId s = 0; s < kSignals; ++s) {
            const Sample x{t, static_cast<double>(t), s, {}};
            out.push_back(late ? fovea::models::as_late(x) : x);
        }
    return out;
}

// The backlog in runs of `per_signal` times, oldest first, each run one engine step.
void late_runs(benchmark::State& state, std::int64_t per_signal) {
    const auto registry = registry_of(kSignals);
    runtime::EngineConfig config;
    config.queue_capacity = 1 << 20;
    config.history.max_capacity = std::size_t{1} << 14;
    std::vector<std::vector<Sample>> runs;
    for (std::int64_t t = kBefore; t < kBefore + kGap; t += per_signal)
        runs.push_back(span_of(t, std::min(t + per_signal, kBefore + kGap), true));
    std::int64_t total = 0;
    for (auto _ : state) {
        state.PauseTiming();
        runtime::Engine engine(registry, config);
        (void)engine.sink().push(span_of(0, kBefore, false));
        (void)engine.sink().push(span_of(kBefore + kGap, kBefore + kGap + kAfter, false));
        engine.step(runtime::kDataDriven);
        state.ResumeTiming();
        for (const auto& run : runs) {
            (void)engine.sink().push(run);
            engine.step(runtime::kDataDriven);
        }
        total += kGap * kSignals;
        if (engine.late_samples() != static_cast<std::uint64_t>(kGap * kSignals))
            state.SkipWithError("late samples lost");
    }
    state.SetItemsProcessed(total);
}

void BM_EngineLateRuns(benchmark::State& state) {
    late_runs(state, 64);  // an NDATA of 4096 metrics: 64 per signal
}
BENCHMARK(BM_EngineLateRuns)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_EngineLateOneByOne(benchmark::State& state) {
    late_runs(state, 1);
}
BENCHMARK(BM_EngineLateOneByOne)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_VectorInsertEach(benchmark::State& state) {
    const auto late = span_of(kBefore, kBefore + kGap, false);
    std::int64_t total = 0;
    for (auto _ : state) {
        state.PauseTiming();
        std::vector<std::vector<Sample>> history(kSignals);
        for (const auto& s : span_of(0, kBefore, false)) history[s.signal].push_back(s);
        for (const auto& s : span_of(kBefore + kGap, kBefore + kGap + kAfter, false))
            history[s.signal].push_back(s);
        state.ResumeTiming();
        for (const Sample& s : late) {
            auto& h = history[s.signal];
            const auto at =
                std::upper_bound(h.begin(), h.end(), s.t_ns,
                                 [](std::int64_t t, const Sample& x) { return t < x.t_ns; });
            h.insert(at, s);
        }
        benchmark::DoNotOptimize(history.data());
        total += kGap * kSignals;
    }
    state.SetItemsProcessed(total);
}
BENCHMARK(BM_VectorInsertEach)->UseRealTime()->Unit(benchmark::kMillisecond);

FOVEA_BENCH_RATE("late samples into the past, runs of 64 per signal", "BM_EngineLateRuns/real_time",
                 "the same engine, one late sample per step", "BM_EngineLateOneByOne/real_time",
                 "Msamples/s", 1e-6);
FOVEA_BENCH_RATE("late samples into the past, runs of 64 per signal (vector)",
                 "BM_EngineLateRuns/real_time", "sorted std::vector, one insert per sample",
                 "BM_VectorInsertEach/real_time", "Msamples/s", 1e-6);

}  // namespace
