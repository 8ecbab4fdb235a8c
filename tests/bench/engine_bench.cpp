// The ingest path: samples from producers through the queue into the process model.
// Peer: boost::lockfree::queue (a lock-free MPMC queue) carrying one sample per
// push/pop into the same process model.

#include <benchmark/benchmark.h>

#include <atomic>
#include <boost/lockfree/queue.hpp>
#include <thread>

#include "models/process_model.h"
#include "runtime/clock.h"
#include "runtime/engine.h"
#include "tests/bench/bench.h"

namespace {

using fovea::models::Sample;
using fovea::models::SignalId;
namespace runtime = fovea::runtime;

constexpr SignalId kSignals = 64;
constexpr std::size_t kBatch = 4096;

// Histories of 16k samples per signal: the benchmarks measure the path, not page faults.
fovea::models::HistoryPolicy small_history() {
    fovea::models::HistoryPolicy p;
    p.max_capacity = std::size_t{1} << 14;
    return p;
}

fovea::models::SignalRegistry registry_of(SignalId n) {
    fovea::models::SignalRegistry r;
    for (SignalId i = 0; i < n; ++i)
        (void)r.add({.name = "s" + std::to_string(i), .expected_period_ns = 1'000'000});
    return r;
}

std::vector<Sample> batch_from(std::int64_t t0) {
    std::vector<Sample> b(kBatch);
    for (std::size_t k = 0; k < kBatch; ++k)
        b[k] = {t0 + static_cast<std::int64_t>(k / kSignals),
                1.0,
                static_cast<SignalId>(k % kSignals),
                {}};
    return b;
}

// What the engine thread alone sustains: drain a full queue, append every sample.
void BM_EngineAppend(benchmark::State& state) {
    const auto registry = registry_of(kSignals);
    runtime::EngineConfig config;
    config.queue_capacity = 1 << 20;
    config.history = small_history();
    runtime::Engine engine(registry, config);
    std::int64_t t = 0, total = 0;
    for (auto _ : state) {
        state.PauseTiming();
        for (int b = 0; b < 64; ++b) {
            engine.sink().offer(batch_from(t));
            t += kBatch / kSignals;
        }
        state.ResumeTiming();
        engine.step(runtime::kDataDriven);
        total += 64 * kBatch;
    }
    if (engine.stats().appended != static_cast<std::uint64_t>(total))
        state.SkipWithError("samples lost");
    state.SetItemsProcessed(total);
}
BENCHMARK(BM_EngineAppend)->UseRealTime();

void BM_LockfreeQueueAppend(benchmark::State& state) {
    const auto registry = registry_of(kSignals);
    fovea::models::ProcessModel model(registry, small_history());
    boost::lockfree::queue<Sample> queue(1 << 20);
    std::int64_t t = 0, total = 0;
    for (auto _ : state) {
        state.PauseTiming();
        for (int b = 0; b < 64; ++b) {
            for (const auto& s : batch_from(t)) queue.push(s);
            t += kBatch / kSignals;
        }
        state.ResumeTiming();
        Sample s;
        while (queue.pop(s)) model.append(s);
        total += 64 * kBatch;
    }
    state.SetItemsProcessed(total);
}
BENCHMARK(BM_LockfreeQueueAppend)->UseRealTime();

// End to end: two producer threads offering batches while the engine thread drains.
void BM_IngestEndToEnd(benchmark::State& state) {
    const auto registry = registry_of(kSignals);
    runtime::EngineConfig config;
    config.queue_capacity = 1 << 18;
    config.history = small_history();
    for (auto _ : state) {
        runtime::Engine engine(registry, config);
        constexpr int kBatchesPerProducer = 256;
        std::atomic<bool> done{false};
        std::thread engine_thread([&] {
            while (!done.load()) engine.step(runtime::kDataDriven, std::chrono::milliseconds(1));
            engine.step(runtime::kDataDriven);
        });
        std::vector<std::thread> producers;
        for (int p = 0; p < 2; ++p)
            producers.emplace_back([&, p] {
                // Each producer owns half the signals, so per-signal time stays ordered.
                auto batch = batch_from(0);
                for (auto& s : batch) s.signal = static_cast<SignalId>((s.signal / 2) * 2 + p);
                for (int b = 0; b < kBatchesPerProducer; ++b) {
                    for (auto& s : batch) s.t_ns += kBatch;
                    engine.sink().push(batch);
                }
            });
        for (auto& th : producers) th.join();
        done.store(true);
        engine_thread.join();
        if (engine.stats().appended != 2u * kBatchesPerProducer * kBatch)
            state.SkipWithError("samples lost");
    }
    state.SetItemsProcessed(state.iterations() * 2 * 256 * static_cast<std::int64_t>(kBatch));
}
BENCHMARK(BM_IngestEndToEnd)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_LockfreeEndToEnd(benchmark::State& state) {
    const auto registry = registry_of(kSignals);
    for (auto _ : state) {
        fovea::models::ProcessModel model(registry, small_history());
        boost::lockfree::queue<Sample> queue(1 << 18);
        std::atomic<int> producing{2};
        std::uint64_t consumed = 0;
        std::thread consumer([&] {
            Sample s;
            while (producing.load() > 0 || !queue.empty())
                while (queue.pop(s)) model.append(s), ++consumed;
        });
        std::vector<std::thread> producers;
        for (int p = 0; p < 2; ++p)
            producers.emplace_back([&, p] {
                auto batch = batch_from(0);
                for (auto& s : batch) s.signal = static_cast<SignalId>((s.signal / 2) * 2 + p);
                for (int b = 0; b < 256; ++b) {
                    for (auto& s : batch) s.t_ns += kBatch;
                    for (const auto& s : batch)
                        while (!queue.push(s)) {
                        }
                }
                producing.fetch_sub(1);
            });
        for (auto& th : producers) th.join();
        consumer.join();
        if (consumed != 2u * 256 * kBatch) state.SkipWithError("samples lost");
    }
    state.SetItemsProcessed(state.iterations() * 2 * 256 * static_cast<std::int64_t>(kBatch));
}
BENCHMARK(BM_LockfreeEndToEnd)->UseRealTime()->Unit(benchmark::kMillisecond);

FOVEA_BENCH_RATE("engine thread append", "BM_EngineAppend/real_time",
                 "boost::lockfree::queue per sample", "BM_LockfreeQueueAppend/real_time",
                 "Msamples/s", 1e-6);
FOVEA_BENCH_RATE("ingest end to end (2 producers)", "BM_IngestEndToEnd/real_time",
                 "boost::lockfree::queue per sample", "BM_LockfreeEndToEnd/real_time", "Msamples/s",
                 1e-6);

}  // namespace
