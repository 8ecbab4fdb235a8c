// The log index on a generated 1 GB candump log (tests/bench/big_candump_log.h):
//  - index build MB/s against a plain read of the whole log by the same reader (the
//    index costs what reading costs, plus an entry every 4096 frames);
//  - a seek to a random time: the reader resumed at the index entry before it and read
//    up to the target, p50 and p99 over 100 random targets, against reading from the
//    start up to the target (3 targets: each reads half the log on average).
//  - the same seek in the largest real MDF4 log (CANedge, 5477 frames, two index entries):
//    the reader resumed at its entry (each data group's record position and reorder
//    state restored) against reading from the start, p50 and p99 over 200 random targets
//    after its second entry (33 s of 45; before it both read from the start), each way.
//    No gigabyte MDF4 exists yet (a generator is under way).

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

void BM_Mdf4SeekLatency(benchmark::State& state) {
    const std::string log = std::string(FOVEA_SOURCE_DIR) +
                            "/tests/data/can/logs/csselectronics__00000005-60FEB5A8.MF4";
    auto built = can::build_log_index(log);
    if (!built || built->entries.size() < 2) std::abort();
    const can::LogIndex& index = *built;
    std::mt19937_64 rng(3);
    std::vector<double> seek_ms, start_ms;
    for (auto _ : state) {
        for (int i = 0; i < 200; ++i) {
            const std::int64_t t =
                index.entries[1].t_ns +
                static_cast<std::int64_t>(
                    rng() % static_cast<std::uint64_t>(index.last_t_ns - index.entries[1].t_ns));
            // Alternately, so that both see the same machine.
            auto start = std::chrono::steady_clock::now();
            auto reader = can::open_log_at(log, index, t);
            if (!reader) std::abort();
            seek_ms.push_back(read_up_to(**reader, t, start));
            start = std::chrono::steady_clock::now();
            auto plain = can::open_log(log);
            start_ms.push_back(read_up_to(**plain, t, start));
        }
    }
    std::sort(seek_ms.begin(), seek_ms.end());
    std::sort(start_ms.begin(), start_ms.end());
    const std::size_t p50 = seek_ms.size() / 2, p99 = seek_ms.size() * 99 / 100;
    fovea::bench::report("log seek p50, 200 KB CANedge MDF4, last 12 s (reader at target)",
                         seek_ms[p50], "read from the start (p50)", start_ms[p50], "ms",
                         fovea::bench::Better::Lower);
    fovea::bench::report("log seek p99, 200 KB CANedge MDF4, last 12 s (reader at target)",
                         seek_ms[p99], "read from the start (p99)", start_ms[p99], "ms",
                         fovea::bench::Better::Lower);
    state.counters["p50_ms"] = seek_ms[p50];
    state.counters["p99_ms"] = seek_ms[p99];
}
BENCHMARK(BM_Mdf4SeekLatency)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
