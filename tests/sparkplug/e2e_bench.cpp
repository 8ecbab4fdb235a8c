// Item 6 of the Sparkplug issue, side by side in one run, through one Debian mosquitto on
// loopback that the bench starts:
// - ours: an EdgePublisher (what `fovea edge` runs, NDATA of up to 1000 metrics) into a
//   control room's BrokerSource -> IngestQueue -> Engine (what a `kind = "sparkplug"` bus
//   runs), the engine stepped by an EngineThread as a session does;
// - the peer: python3-paho-mqtt publishing the same samples as JSON arrays, 1000 to a
//   message, to a python3-paho-mqtt subscriber that takes each message apart.
// The control room's ingest is observed by an EngineObserver of the bench (the samples as
// the engine hands them to its observers, after they are in the histories), the control
// room itself unchanged. Latency is that instant on the wall clock minus the sample's time,
// which the edge stamped from the same host's wall clock when the sample was made; the peer
// measures the same way (time.time_ns() on arrival minus the time in the message).
// Rows: samples/s end to end (goal >= 1 M/s) and p50/p99 latency at 100 k samples/s
// offered (goal p99 <= 20 ms).

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "adapters/sparkplug/broker_source.h"
#include "adapters/sparkplug/edge_publisher.h"
#include "adapters/sparkplug/payload.h"
#include "runtime/clock.h"
#include "runtime/engine.h"
#include "runtime/engine_thread.h"
#include "runtime/sample_log_observer.h"
#include "tests/bench/bench.h"
#include "tests/sparkplug/peers.h"
#include "tests/sparkplug/subscriber.h"
#include "tests/support/files.h"

namespace {

using namespace std::chrono_literals;
namespace sp = fovea::adapters::sparkplug;
using fovea::models::Sample;

constexpr int kSignals = 100;
constexpr std::size_t kThroughputSamples = 1'000'000;
constexpr double kOfferedRate = 100'000;          // samples/s for the latency figures
constexpr std::size_t kLatencySamples = 300'000;  // 3 s at the offered rate
constexpr std::size_t kBatch = 1000;              // metrics an NDATA / samples a JSON message

std::int64_t wall_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
}

fovea::models::SignalRegistry edge_registry() {
    fovea::models::SignalRegistry r;
    for (int i = 0; i < kSignals; ++i) (void)r.add({.name = "s" + std::to_string(i)});
    return r;
}

// What the control room's engine hands its observers: how many, the newest arrival, and
// with `keep_latencies` each sample's wall-clock arrival minus its time.
class IngestObserver final : public fovea::runtime::EngineObserver {
  public:
    explicit IngestObserver(bool keep_latencies) : keep_latencies_(keep_latencies) {}
    void on_samples(std::span<const Sample> samples) override {
        const std::int64_t now = wall_ns();
        if (keep_latencies_)
            for (const Sample& s : samples) latencies_.push_back(now - s.t_ns);
        last_arrival_ns_ = now;
        count_.fetch_add(samples.size(), std::memory_order_release);
    }
    std::size_t count() const { return count_.load(std::memory_order_acquire); }
    // After the engine thread stopped.
    std::int64_t last_arrival_ns() const { return last_arrival_ns_; }
    std::vector<std::int64_t>& latencies() { return latencies_; }

  private:
    bool keep_latencies_;
    std::atomic<std::size_t> count_{0};
    std::int64_t last_arrival_ns_ = 0;
    std::vector<std::int64_t> latencies_;
};

// One control room (a sparkplug bus of node "n" in group "bench"; with `samples`, writing
// every sample there as `fovea run --samples` does) and one edge, through `broker`.
class Path {
  public:
    Path(const fovea::testing::Mosquitto& broker, bool keep_latencies, std::FILE* samples = nullptr)
        : observer_(keep_latencies) {
        sp::SparkplugBusConfig bus;
        bus.name = "plant";
        bus.group = "bench";
        bus.nodes = {"n"};
        bus.connection.broker = broker.url();
        bus.discovery_ns = 20'000'000'000;
        auto source = sp::BrokerSource::create(bus, {});
        if (!source) return;
        source_ = std::move(*source);
        // The birth defines the control room's signals: subscribe before the edge is born.
        std::thread discovery([&] { discovered_ = source_->discover(registry_, diagnostics_); });
        const auto give_up = std::chrono::steady_clock::now() + 10s;
        while (source_->status().state != fovea::adapters::LinkState::Up &&
               std::chrono::steady_clock::now() < give_up)
            std::this_thread::sleep_for(5ms);
        std::this_thread::sleep_for(200ms);  // the SUBSCRIBE is through
        sp::EdgeConfig c{.group = "bench", .node = "n", .max_batch = kBatch};
        c.connection.broker = broker.url();
        if (auto e = sp::EdgePublisher::create(c, edge_registry_); e && (*e)->start())
            edge_ = std::move(*e);
        discovery.join();
        if (!edge_ || !discovered_ || registry_.size() != kSignals) return;
        engine_ =
            std::make_unique<fovea::runtime::Engine>(registry_, fovea::runtime::EngineConfig{});
        if (samples) {
            samples_ = std::make_unique<fovea::runtime::SampleLogObserver>(registry_, samples);
            engine_->add_observer(*samples_);
        }
        engine_->add_observer(observer_);
        // What a session runs (its 10 ms tick wait; a sample wakes it at once).
        engine_thread_ = std::make_unique<fovea::runtime::EngineThread>(*engine_, clock_);
        engine_thread_->start();
        source_->start(engine_->sink());
    }
    ~Path() {
        if (edge_) edge_->stop(1'000'000'000);
        if (source_) source_->stop();
        if (engine_thread_) engine_thread_->stop();
    }
    bool ready() const { return engine_ != nullptr; }
    sp::EdgePublisher& edge() { return *edge_; }
    // The edge's signal ids are the control room's in birth order: "n.s0" ... "n.s99".
    bool wait_ingested(std::size_t n, std::chrono::seconds limit) {
        const auto give_up = std::chrono::steady_clock::now() + limit;
        while (observer_.count() < n)
            if (std::chrono::steady_clock::now() > give_up)
                return false;
            else
                std::this_thread::sleep_for(1ms);
        engine_thread_->stop();
        return true;
    }
    IngestObserver& observer() { return observer_; }

  private:
    fovea::models::SignalRegistry edge_registry_ = edge_registry();
    fovea::models::SignalRegistry registry_;
    fovea::models::Diagnostics diagnostics_;
    fovea::models::Expected<void, std::string> discovered_ =
        fovea::models::unexpected(std::string("not yet"));
    std::unique_ptr<sp::BrokerSource> source_;
    std::unique_ptr<sp::EdgePublisher> edge_;
    std::unique_ptr<fovea::runtime::Engine> engine_;
    std::unique_ptr<fovea::runtime::SampleLogObserver> samples_;
    IngestObserver observer_;
    fovea::runtime::LiveClock clock_;
    std::unique_ptr<fovea::runtime::EngineThread> engine_thread_;
};

// The latency's pieces, seen by a second subscriber of the edge's NDATA beside the control
// room (another client of the same broker, as the control room's message callback sees the
// message): per sample, the NDATA's timestamp (the edge stamps it when it sends the batch,
// whole milliseconds, 6.4.5) minus the sample's time is the wait in the edge's batch; the
// arrival minus the NDATA's timestamp is the broker's leg; the arrival minus the sample's time
// is what the python peer measures (on_message).
class Tap {
  public:
    explicit Tap(const fovea::testing::Mosquitto& broker)
        : subscriber_(broker.url(), "fovea-bench-tap", "spBv1.0/bench/NDATA/n", 0,
                      [this](std::string_view, std::span<const std::uint8_t> bytes) {
                          const std::int64_t now = wall_ns();
                          auto payload = sp::decode(bytes);
                          if (!payload || !payload->t_ns) return;
                          std::lock_guard lock(mutex_);
                          transport_.push_back(now - *payload->t_ns);
                          for (const sp::Metric& m : payload->metrics)
                              if (m.t_ns) {
                                  batch_wait_.push_back(*payload->t_ns - *m.t_ns);
                                  arrival_.push_back(now - *m.t_ns);
                              }
                      }) {}
    // After the run: per sample and per message.
    std::vector<std::int64_t> batch_wait() {
        std::lock_guard lock(mutex_);
        return batch_wait_;
    }
    std::vector<std::int64_t> transport() {
        std::lock_guard lock(mutex_);
        return transport_;
    }
    std::vector<std::int64_t> arrival() {
        std::lock_guard lock(mutex_);
        return arrival_;
    }

  private:
    std::mutex mutex_;
    std::vector<std::int64_t> batch_wait_, transport_, arrival_;
    fovea::testing::Subscriber subscriber_;  // last: its handler fills the members above
};

// `n` samples, kSignals at each time, the time of each tick from `stamp(tick)`.
template <class Stamp>
void publish_ticks(sp::EdgePublisher& edge, std::size_t n, std::size_t ticks_per_call,
                   Stamp stamp) {
    std::vector<Sample> chunk;
    for (std::size_t made = 0, tick = 0; made < n; ++tick) {
        const std::int64_t t = stamp(tick);
        for (int s = 0; s < kSignals && made < n; ++s, ++made)
            chunk.push_back(
                {t, static_cast<double>(made % 1000), static_cast<fovea::models::SignalId>(s), {}});
        if ((tick + 1) % ticks_per_call == 0 || made == n) {
            edge.publish(chunk);
            chunk.clear();
        }
    }
}

// CPU seconds this process (edge, control room, engine) used so far: the figure that the
// shared machine's load does not change, unlike samples/s.
double cpu_seconds() {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
}

double percentile(std::vector<std::int64_t>& v, double p) {
    if (v.empty()) return 0;
    const auto at = v.begin() + static_cast<std::ptrdiff_t>(p * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), at, v.end());
    return static_cast<double>(*at);
}

// state.range(0): 1 with the --samples writer.
void BM_EdgeToControlRoom(benchmark::State& state) {
    fovea::testing::TempDir dir("e2e_bench");
    fovea::testing::Mosquitto broker(dir.path() / "broker");
    double cpu = 0;
    for (auto _ : state) {
        std::unique_ptr<std::FILE, int (*)(std::FILE*)> samples(
            state.range(0) ? std::fopen((dir.path() / "samples.csv").c_str(), "wb") : nullptr,
            &std::fclose);
        Path path(broker, false, samples.get());
        if (!path.ready()) return state.SkipWithError("no control room or edge");
        const std::int64_t t0 = wall_ns();
        const double cpu0 = cpu_seconds();
        // As a replay at full speed hands them over: 10 times of every signal a call.
        publish_ticks(path.edge(), kThroughputSamples, 10,
                      [t0](std::size_t tick) { return t0 + static_cast<std::int64_t>(tick); });
        if (!path.wait_ingested(kThroughputSamples, 120s))
            return state.SkipWithError("not all samples reached the control room");
        cpu += cpu_seconds() - cpu0;
        state.SetIterationTime(static_cast<double>(path.observer().last_arrival_ns() - t0) / 1e9);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kThroughputSamples));
    // Edge and control room together, per million samples (the broker is a process of its own).
    state.counters["cpu_s_per_M"] =
        cpu / (static_cast<double>(state.iterations() * kThroughputSamples) / 1e6);
}
BENCHMARK(BM_EdgeToControlRoom)
    ->Arg(0)
    ->Arg(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// The peer's subscriber and publisher, `count` samples at `rate` (0: full speed); the
// subscriber's summary.
nlohmann::json run_json_peer(const fovea::testing::Mosquitto& broker,
                             const std::filesystem::path& dir, std::size_t count, double rate) {
    const std::string script = FOVEA_SOURCE_DIR "/tests/sparkplug/peers/json_peer.py";
    const auto out = dir / "peer.json", ready = dir / "peer.ready";
    std::filesystem::remove(out);
    std::filesystem::remove(ready);
    fovea::testing::Process sub({"/usr/bin/python3", script, "sub", std::to_string(broker.port()),
                                 "bench/json", std::to_string(count), out.string(), ready.string()},
                                dir / "sub.log");
    const auto give_up = std::chrono::steady_clock::now() + 20s;
    while (!std::filesystem::exists(ready) && std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(10ms);
    fovea::testing::Process pub({"/usr/bin/python3", script, "pub", std::to_string(broker.port()),
                                 "bench/json", std::to_string(count), std::to_string(kSignals),
                                 std::to_string(rate), std::to_string(kBatch)},
                                dir / "pub.log");
    pub.wait();
    if (!sub.wait_for(300s)) return {};
    std::ifstream in(out);
    if (!in) return {};
    return nlohmann::json::parse(in, nullptr, false);
}

void BM_PahoJsonPeer(benchmark::State& state) {
    fovea::testing::TempDir dir("e2e_bench");
    fovea::testing::Mosquitto broker(dir.path() / "broker");
    for (auto _ : state) {
        const auto summary = run_json_peer(broker, dir.path(), kThroughputSamples, 0);
        if (!summary.is_object() || summary.value("samples", 0u) < kThroughputSamples)
            return state.SkipWithError("the paho peer did not deliver every sample");
        const auto span = summary["last_arrival_ns"].get<std::int64_t>() -
                          summary["first_t_ns"].get<std::int64_t>();
        state.SetIterationTime(static_cast<double>(span) / 1e9);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kThroughputSamples));
}
BENCHMARK(BM_PahoJsonPeer)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(2);

FOVEA_BENCH_RATE(
    "sparkplug end to end: edge -> mosquitto -> control room engine, 1000 a "
    "message (goal >= 1 M/s)",
    "BM_EdgeToControlRoom/0/iterations:3/manual_time",
    "python3-paho-mqtt JSON publisher -> mosquitto -> paho subscriber",
    "BM_PahoJsonPeer/iterations:2/manual_time", "Msamples/s", 1e-6);
FOVEA_BENCH_RATE("sparkplug end to end, the control room writing --samples (goal >= 1 M/s)",
                 "BM_EdgeToControlRoom/1/iterations:3/manual_time",
                 "python3-paho-mqtt JSON publisher -> mosquitto -> paho subscriber",
                 "BM_PahoJsonPeer/iterations:2/manual_time", "Msamples/s", 1e-6);

// Latency at 100 k samples/s offered: both sides measured in one benchmark so that the rows
// come from the same run, on the same loaded machine.
void BM_LatencyAt100k(benchmark::State& state) {
    fovea::testing::TempDir dir("e2e_bench");
    fovea::testing::Mosquitto broker(dir.path() / "broker");
    for (auto _ : state) {
        std::vector<std::int64_t> ours, batch_wait, transport, arrival;
        {
            Tap tap(broker);
            Path path(broker, true);
            if (!path.ready()) return state.SkipWithError("no control room or edge");
            // One time of every signal each kSignals / kOfferedRate s (1 ms), stamped when made.
            const auto period =
                std::chrono::nanoseconds(static_cast<std::int64_t>(kSignals * 1e9 / kOfferedRate));
            const auto start = std::chrono::steady_clock::now();
            publish_ticks(path.edge(), kLatencySamples, 1, [&](std::size_t tick) {
                std::this_thread::sleep_until(start + period * static_cast<std::int64_t>(tick));
                return wall_ns();
            });
            if (!path.wait_ingested(kLatencySamples, 60s))
                return state.SkipWithError("not all samples reached the control room");
            ours = std::move(path.observer().latencies());
            batch_wait = tap.batch_wait();
            transport = tap.transport();
            arrival = tap.arrival();
        }
        auto peer = run_json_peer(broker, dir.path(), kLatencySamples, kOfferedRate);
        if (!peer.is_object() || peer.value("samples", 0u) < kLatencySamples)
            return state.SkipWithError("the paho peer did not deliver every sample");
        auto theirs = peer["latencies_ns"].get<std::vector<std::int64_t>>();
        const double ms = 1e-6;
        const double p50 = percentile(ours, 0.5) * ms, p99 = percentile(ours, 0.99) * ms;
        const double peer_p50 = percentile(theirs, 0.5) * ms,
                     peer_p99 = percentile(theirs, 0.99) * ms;
        state.counters["p50_ms"] = p50;
        state.counters["p99_ms"] = p99;
        state.counters["batch_wait_p50_ms"] = percentile(batch_wait, 0.5) * ms;
        state.counters["batch_wait_p99_ms"] = percentile(batch_wait, 0.99) * ms;
        state.counters["broker_leg_p50_ms"] = percentile(transport, 0.5) * ms;
        state.counters["broker_leg_p99_ms"] = percentile(transport, 0.99) * ms;
        state.counters["callback_p50_ms"] = percentile(arrival, 0.5) * ms;
        state.counters["callback_p99_ms"] = percentile(arrival, 0.99) * ms;
        state.counters["peer_p50_ms"] = peer_p50;
        state.counters["peer_p99_ms"] = peer_p99;
        const std::string paho = "python3-paho-mqtt JSON, same rate and batching";
        using fovea::bench::Better;
        fovea::bench::report("sparkplug sample -> control room ingest p50 at 100 k samples/s", p50,
                             paho, peer_p50, "ms", Better::Lower);
        fovea::bench::report(
            "sparkplug sample -> control room ingest p99 at 100 k samples/s (goal <= 20 ms)", p99,
            paho, peer_p99, "ms", Better::Lower);
    }
}
BENCHMARK(BM_LatencyAt100k)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
