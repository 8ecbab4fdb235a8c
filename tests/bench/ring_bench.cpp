// Ring append and windowed read, against a boost::circular_buffer behind a
// std::shared_mutex: what a multi-reader history looks like without the seqlock.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <boost/circular_buffer.hpp>
#include <mutex>
#include <shared_mutex>

#include "models/ring.h"
#include "models/sample.h"
#include "tests/bench/bench.h"

namespace {

using fovea::models::Ring;
using fovea::models::Sample;

constexpr std::size_t kCapacity = std::size_t{1} << 16;
constexpr std::int64_t kWindow = 10'000;

Sample nth(std::int64_t i) {
    return {i * 10, static_cast<double>(i), 0, {}};
}

struct LockedHistory {
    std::shared_mutex mutex;
    boost::circular_buffer<Sample> buffer{kCapacity};
    void push(const Sample& s) {
        std::unique_lock lock(mutex);
        buffer.push_back(s);
    }
    void read_window(std::int64_t from, std::int64_t to, std::vector<Sample>& out) {
        std::shared_lock lock(mutex);
        auto by_time = [](const Sample& s, std::int64_t t) { return s.t_ns < t; };
        const auto first = std::lower_bound(buffer.begin(), buffer.end(), from, by_time);
        const auto last = std::upper_bound(
            first, buffer.end(), to, [](std::int64_t t, const Sample& s) { return t < s.t_ns; });
        out.assign(first, last);
    }
};

void BM_RingPush(benchmark::State& state) {
    Ring<Sample> ring(kCapacity);
    std::int64_t i = 0;
    for (auto _ : state) {
        for (int k = 0; k < 1024; ++k) ring.push(nth(i++));
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(i);
}
BENCHMARK(BM_RingPush);

void BM_LockedPush(benchmark::State& state) {
    LockedHistory h;
    std::int64_t i = 0;
    for (auto _ : state) {
        for (int k = 0; k < 1024; ++k) h.push(nth(i++));
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(i);
}
BENCHMARK(BM_LockedPush);

void BM_RingWindow10k(benchmark::State& state) {
    Ring<Sample> ring(kCapacity);
    for (std::int64_t i = 0; i < 3 * static_cast<std::int64_t>(kCapacity); ++i) ring.push(nth(i));
    std::vector<Sample> out;
    const std::int64_t newest = (3 * static_cast<std::int64_t>(kCapacity) - 1) * 10;
    for (auto _ : state) {
        ring.read_window(newest - (kWindow - 1) * 10, newest, out);
        benchmark::DoNotOptimize(out.data());
    }
    if (out.size() != kWindow) state.SkipWithError("wrong window size");
    state.SetItemsProcessed(state.iterations() * kWindow);
}
BENCHMARK(BM_RingWindow10k);

void BM_LockedWindow10k(benchmark::State& state) {
    LockedHistory h;
    for (std::int64_t i = 0; i < 3 * static_cast<std::int64_t>(kCapacity); ++i) h.push(nth(i));
    std::vector<Sample> out;
    const std::int64_t newest = (3 * static_cast<std::int64_t>(kCapacity) - 1) * 10;
    for (auto _ : state) {
        h.read_window(newest - (kWindow - 1) * 10, newest, out);
        benchmark::DoNotOptimize(out.data());
    }
    if (out.size() != kWindow) state.SkipWithError("wrong window size");
    state.SetItemsProcessed(state.iterations() * kWindow);
}
BENCHMARK(BM_LockedWindow10k);

FOVEA_BENCH_RATE("ring append", "BM_RingPush", "circular_buffer+shared_mutex", "BM_LockedPush",
                 "Msamples/s", 1e-6);
FOVEA_BENCH_TIME("ring window read (10,000 samples)", "BM_RingWindow10k",
                 "circular_buffer+shared_mutex", "BM_LockedWindow10k", "us", 1e-3);

}  // namespace
