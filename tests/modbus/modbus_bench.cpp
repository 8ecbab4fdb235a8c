// Modbus TCP polling on loopback: our poller against Debian's pymodbus synchronous client,
// both reading 1, 10 and 125 holding registers per request from the same small libmodbus
// server (fast enough not to be the bottleneck), one after the other in one run.
//   rate: polls per second on one persistent connection (ours: the whole ModbusSource
//         thread, schedule, decode and sink included);
//   latency: the median time of one request (ours: one read plus decoding every register).

#include <modbus/modbus.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include <fmt/format.h>

#include "adapters/modbus/decode.h"
#include "adapters/modbus/detail/client.h"
#include "adapters/modbus/modbus_source.h"
#include "tests/bench/bench.h"

namespace {

using namespace fovea::adapters::modbus;
using Clock = std::chrono::steady_clock;
constexpr double kSeconds = 1.0;

// A libmodbus TCP server on 127.0.0.1 (a port the kernel picks), one connection at a time.
class BenchServer {
  public:
    BenchServer() {
        ctx_ = modbus_new_tcp("127.0.0.1", 0);
        mapping_ = modbus_mapping_new(0, 0, 200, 0);
        for (int i = 0; i < 200; ++i)
            mapping_->tab_registers[i] = static_cast<std::uint16_t>(i * 3);
        listen_ = modbus_tcp_listen(ctx_, 4);
        sockaddr_in addr{};
        socklen_t len = sizeof addr;
        ::getsockname(listen_, reinterpret_cast<sockaddr*>(&addr), &len);
        port_ = ntohs(addr.sin_port);
        modbus_set_indication_timeout(ctx_, 0, 100'000);  // so that stop() is noticed
        thread_ = std::thread([this] { run(); });
    }
    ~BenchServer() {
        stop_ = true;
        thread_.join();
        ::close(listen_);
        modbus_mapping_free(mapping_);
        modbus_free(ctx_);
    }
    int port() const { return port_; }

  private:
    void run() {
        std::uint8_t query[MODBUS_TCP_MAX_ADU_LENGTH];
        while (!stop_) {
            pollfd p{listen_, POLLIN, 0};
            if (::poll(&p, 1, 100) <= 0) continue;
            int s = listen_;
            if (modbus_tcp_accept(ctx_, &s) < 0) continue;
            while (!stop_) {
                const int rc = modbus_receive(ctx_, query);
                if (rc > 0)
                    modbus_reply(ctx_, query, rc, mapping_);
                else if (rc < 0 && errno != ETIMEDOUT)
                    break;
            }
            modbus_close(ctx_);
        }
    }
    modbus_t* ctx_;
    modbus_mapping_t* mapping_;
    int listen_ = -1, port_ = 0;
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

class CountingSink final : public fovea::models::SampleSink {
  public:
    std::size_t offer(std::span<const fovea::models::Sample> batch) override {
        samples += batch.size();
        return batch.size();
    }
    bool push(std::span<const fovea::models::Sample> batch) override {
        return offer(batch) == batch.size();
    }
    std::atomic<std::uint64_t> samples{0};
};

LineConfig bench_line(int port, int count) {
    LineConfig line;
    line.name = "bench";
    line.host = "127.0.0.1";
    line.port = port;
    DeviceConfig d;
    d.name = "bench";
    PollGroupConfig g{"all", 1, {}};  // 1 ns: always due, polls back to back
    for (int i = 0; i < count; ++i) {
        PointConfig p;
        p.signal = "r" + std::to_string(i);
        p.id = static_cast<fovea::models::SignalId>(i);
        p.address = i;
        g.points.push_back(p);
    }
    d.polls.push_back(std::move(g));
    line.devices.push_back(std::move(d));
    return line;
}

double our_rate(int port, int count) {
    ModbusSource source(bench_line(port, count));
    CountingSink sink;
    const auto start = Clock::now();
    source.start(sink);
    std::this_thread::sleep_for(std::chrono::duration<double>(kSeconds));
    source.stop();
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    const auto st = source.stats();
    if (st.ok != st.polls || sink.samples != st.ok * static_cast<std::uint64_t>(count)) return 0;
    return static_cast<double>(st.polls) / elapsed;
}

double our_median_us(int port, int count) {
    const LineConfig line = bench_line(port, count);
    fovea::adapters::modbus::detail::Client client(line);
    if (!client.connect()) return 0;
    client.select_device(line.devices[0]);
    std::vector<std::uint16_t> words(count);
    std::vector<std::uint8_t> bits;
    std::vector<double> latencies;
    double checksum = 0;
    const auto end = Clock::now() + std::chrono::duration<double>(kSeconds);
    while (Clock::now() < end) {
        const auto t0 = Clock::now();
        if (client.read(Table::Holding, 0, count, words, bits).outcome != Outcome::Ok) return 0;
        for (const auto& p : line.devices[0].polls[0].points)
            checksum += to_physical(p, decode_raw(p, std::span(words).subspan(p.address, 1)));
        latencies.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    }
    benchmark::DoNotOptimize(checksum);
    std::nth_element(latencies.begin(), latencies.begin() + latencies.size() / 2, latencies.end());
    return latencies[latencies.size() / 2];
}

struct PeerResult {
    double rate = 0, median_us = 0;
};

PeerResult pymodbus(int port, int count) {
    const std::string cmd =
        fmt::format("/usr/bin/python3 {}/tests/modbus/peers/pymodbus_client_bench.py {} {} {}",
                    FOVEA_SOURCE_DIR, port, count, kSeconds);
    std::FILE* p = popen(cmd.c_str(), "r");
    PeerResult r;
    long polls = 0;
    double seconds = 0;
    if (p &&
        std::fscanf(p, "polls %ld seconds %lf median_us %lf", &polls, &seconds, &r.median_us) ==
            3 &&
        seconds > 0)
        r.rate = static_cast<double>(polls) / seconds;
    if (p) pclose(p);
    return r;
}

void BM_ModbusTcpPoll(benchmark::State& state) {
    const int count = static_cast<int>(state.range(0));
    BenchServer server;
    for (auto _ : state) {
        const double rate = our_rate(server.port(), count);
        const double median = our_median_us(server.port(), count);
        const PeerResult peer = pymodbus(server.port(), count);
        if (rate <= 0 || median <= 0 || peer.rate <= 0) {
            state.SkipWithError("a poll failed or pymodbus did not run");
            return;
        }
        state.counters["ours_polls_per_s"] = rate;
        state.counters["pymodbus_polls_per_s"] = peer.rate;
        state.counters["ours_median_us"] = median;
        state.counters["pymodbus_median_us"] = peer.median_us;
        using fovea::bench::Better;
        fovea::bench::report(fmt::format("modbus tcp poll rate, {} registers", count), rate,
                             "pymodbus 3.0 sync client", peer.rate, "polls/s", Better::Higher);
        fovea::bench::report(fmt::format("modbus tcp poll latency (median), {} registers", count),
                             median, "pymodbus 3.0 sync client", peer.median_us, "us",
                             Better::Lower);
    }
}
BENCHMARK(BM_ModbusTcpPoll)
    ->Arg(1)
    ->Arg(10)
    ->Arg(125)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
