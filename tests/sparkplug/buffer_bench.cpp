// Store and forward's two rates, side by side, through Debian's mosquitto on loopback:
// the live publish rate of an edge (samples handed to the publisher until the broker
// acknowledged all of them, QoS 1, 1000 samples an NDATA) and the rate at which the same
// edge sends a full buffer again after its primary host comes online (no rate bound).
// Samples/s.

#include <benchmark/benchmark.h>

#include <chrono>
#include <functional>
#include <thread>

#include "adapters/sparkplug/edge_publisher.h"
#include "adapters/sparkplug/host_state.h"
#include "tests/bench/bench.h"
#include "tests/sparkplug/peers.h"
#include "tests/support/files.h"

namespace {

using namespace std::chrono_literals;
namespace sp = fovea::adapters::sparkplug;

constexpr int kSignals = 50;
constexpr std::size_t kSamples = 400'000;

fovea::models::SignalRegistry registry() {
    fovea::models::SignalRegistry r;
    for (int i = 0; i < kSignals; ++i) (void)r.add({.name = "s" + std::to_string(i)});
    return r;
}

std::vector<fovea::models::Sample> samples() {
    std::vector<fovea::models::Sample> out(kSamples);
    for (std::size_t i = 0; i < kSamples; ++i) {
        out[i].signal = static_cast<fovea::models::SignalId>(i % kSignals);
        out[i].t_ns = 1'700'000'000'000'000'000 + static_cast<std::int64_t>(i) * 10'000;
        out[i].value = static_cast<double>(i % 1000);
    }
    return out;
}

bool wait_until(const std::function<bool()>& done, std::chrono::seconds limit) {
    const auto give_up = std::chrono::steady_clock::now() + limit;
    while (!done()) {
        if (std::chrono::steady_clock::now() > give_up) return false;
        std::this_thread::sleep_for(1ms);
    }
    return true;
}

std::unique_ptr<sp::EdgePublisher> edge(const fovea::testing::Mosquitto& broker,
                                        const std::filesystem::path& buffer,
                                        const fovea::models::SignalRegistry& r,
                                        const std::string& host) {
    sp::EdgeConfig c{.group = "bench", .node = "n", .primary_host = host};
    c.connection.broker = broker.url();
    c.buffer_dir = buffer;
    c.resend_rate = 1e6;  // unbounded: what the buffer and the broker can do
    auto e = sp::EdgePublisher::create(c, r);
    if (!e) return nullptr;
    if (!(*e)->start()) return nullptr;
    return std::move(*e);
}

void BM_LivePublish(benchmark::State& state) {
    fovea::testing::TempDir dir("buffer_bench");
    fovea::testing::Mosquitto broker(dir.path() / "broker");
    const auto r = registry();
    const auto input = samples();
    for (auto _ : state) {
        auto e = edge(broker, dir.path() / "buffer", r, "");
        if (!e || !e->wait_born(10'000'000'000)) return state.SkipWithError("no birth");
        const auto t0 = std::chrono::steady_clock::now();
        for (std::size_t i = 0; i < input.size(); i += 100)
            e->publish(std::span(input).subspan(i, 100));
        if (!wait_until([&] { return e->stats().acknowledged_samples >= kSamples; }, 120s))
            return state.SkipWithError("not all acknowledged");
        state.SetIterationTime(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        e->stop();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kSamples));
}
BENCHMARK(BM_LivePublish)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_ResendFromBuffer(benchmark::State& state) {
    fovea::testing::TempDir dir("buffer_bench");
    fovea::testing::Mosquitto broker(dir.path() / "broker");
    const auto r = registry();
    const auto input = samples();
    int round = 0;
    for (auto _ : state) {
        // A primary host that is not there yet: everything goes to the buffer.
        const std::string host = "host" + std::to_string(round++);
        auto e = edge(broker, dir.path() / "buffer", r, host);
        if (!e) return state.SkipWithError("no edge");
        for (std::size_t i = 0; i < input.size(); i += 100)
            e->publish(std::span(input).subspan(i, 100));
        if (!wait_until([&] { return e->stats().buffer.appended_samples >= kSamples; }, 60s))
            return state.SkipWithError("not all buffered");
        // The host comes online (retained STATE, as a control room publishes it).
        const auto t0 = std::chrono::steady_clock::now();
        fovea::testing::Process pub(
            {"mosquitto_pub", "-p", std::to_string(broker.port()), "-t", sp::state_topic(host),
             "-r", "-q", "1", "-m", sp::state_payload(true, 0)},
            dir.path() / "pub.out");
        pub.wait();
        if (!wait_until([&] { return e->stats().acknowledged_samples >= kSamples; }, 120s))
            return state.SkipWithError("not all sent again");
        state.SetIterationTime(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        e->stop();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kSamples));
}
BENCHMARK(BM_ResendFromBuffer)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);

FOVEA_BENCH_RATE("sparkplug edge: backlog sent from the --buffer",
                 "BM_ResendFromBuffer/iterations:3/manual_time", "live publish, same edge",
                 "BM_LivePublish/iterations:3/manual_time", "Msamples/s", 1e-6);

}  // namespace
