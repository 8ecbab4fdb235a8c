// The log index on a generated 1 GB candump log (tests/bench/big_candump_log.h):
//  - index build MB/s against a plain read of the whole log by the same reader (the
//    index costs what reading costs, plus an entry every 4096 frames);
//  - a seek to a random time: the reader resumed at the index entry before it and read
//    up to the target, p50 and p99 over 100 random targets, against reading from the
//    start up to the target (3 targets: each reads half the log on average).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "adapters/can/candump.h"
#include "adapters/can/log_index.h"
#include "adapters/can/log_reader.h"
#include "adapters/sim/demo_can.h"
#include "tests/bench/bench.h"
#include "tests/bench/big_candump_log.h"

namespace {

namespace can = fovea::adapters::can;

const std::string& big_log() {
    return fovea::bench::big_candump_log();
}

const can::LogIndex& big_index() {
    static const can::LogIndex index = [] {
        auto built = can::build_log_index(big_log());
        if (!built) std::abort();
        return std::move(*built);
    }();
    return index;
}

void BM_IndexBuild(benchmark::State& state) {
    const std::string& log = big_log();
    std::uint64_t bytes = 0;
    for (auto _ : state) {
        auto index = can::build_log_index(log);
        benchmark::DoNotOptimize(index);
        bytes += index->log.size;
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(bytes));
}
// One pass each (a pass reads 1 GB); wall time, since reading is what is measured.
BENCHMARK(BM_IndexBuild)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_PlainRead(benchmark::State& state) {
    const std::string& log = big_log();
    std::vector<can::CanFrame> batch(4096);
    std::uint64_t bytes = 0;
    for (auto _ : state) {
        auto reader = can::open_log(log);
        while ((*reader)->read(batch)) benchmark::DoNotOptimize(batch.data());
        bytes += (*reader)->stats().bytes;
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(bytes));
}
BENCHMARK(BM_PlainRead)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);

FOVEA_BENCH_RATE("log index build, 1 GB candump", "BM_IndexBuild/iterations:1/real_time",
                 "plain read (same reader)", "BM_PlainRead/iterations:1/real_time", "MB/s", 1e-6);

// Reads from `reader` up to the first frame at or after `t`; the time it took, in ms.
double read_up_to(can::LogReader& reader, std::int64_t t,
                  std::chrono::steady_clock::time_point start) {
    std::vector<can::CanFrame> batch(256);
    while (const std::size_t n = reader.read(batch))
        if (batch[n - 1].t_ns >= t) break;
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
}

void BM_SeekLatency(benchmark::State& state) {
    const std::string& log = big_log();
    const can::LogIndex& index = big_index();
    std::mt19937_64 rng(3);
    std::vector<double> ms;
    for (auto _ : state) {
        ms.clear();
        for (int i = 0; i < 100; ++i) {
            const std::int64_t t =
                index.first_t_ns +
                static_cast<std::int64_t>(
                    rng() % static_cast<std::uint64_t>(index.last_t_ns - index.first_t_ns));
            const auto start = std::chrono::steady_clock::now();
            auto reader = can::open_log_at(log, index, t);
            if (!reader) std::abort();
            ms.push_back(read_up_to(**reader, t, start));
        }
    }
    std::sort(ms.begin(), ms.end());
    double from_start = 0;
    for (int i = 0; i < 3; ++i) {
        const std::int64_t t =
            index.first_t_ns + (index.last_t_ns - index.first_t_ns) / 4 * (i + 1);
        const auto start = std::chrono::steady_clock::now();
        auto reader = can::open_log(log);
        from_start += read_up_to(**reader, t, start) / 3;
    }
    fovea::bench::report("log seek p50, 1 GB candump (reader at target)", ms[49],
                         "read from the start (mean of 3)", from_start, "ms",
                         fovea::bench::Better::Lower);
    fovea::bench::report("log seek p99, 1 GB candump (reader at target)", ms[98],
                         "read from the start (mean of 3)", from_start, "ms",
                         fovea::bench::Better::Lower);
    state.counters["p50_ms"] = ms[49];
    state.counters["p99_ms"] = ms[98];
}
BENCHMARK(BM_SeekLatency)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
