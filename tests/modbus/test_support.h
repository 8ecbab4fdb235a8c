#pragma once
// What the Modbus tests share: a sink that keeps every sample and can be waited on, and
// small builders for line and device configs.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "adapters/modbus/config.h"
#include "models/sample_sink.h"

namespace fovea::testing {

class CollectingSink final : public models::SampleSink {
  public:
    std::size_t offer(std::span<const models::Sample> batch) override {
        {
            std::lock_guard lock(mutex_);
            samples_.insert(samples_.end(), batch.begin(), batch.end());
        }
        changed_.notify_all();
        return batch.size();
    }
    bool push(std::span<const models::Sample> batch) override {
        offer(batch);
        return true;
    }
    std::vector<models::Sample> samples() const {
        std::lock_guard lock(mutex_);
        return samples_;
    }
    // Waits until `done(samples)` holds or `limit` passes (a generous bound on a hang,
    // never a measurement); returns whether it held.
    bool wait_for(const std::function<bool(const std::vector<models::Sample>&)>& done,
                  std::chrono::milliseconds limit = std::chrono::milliseconds(15000)) {
        std::unique_lock lock(mutex_);
        return changed_.wait_for(lock, limit, [&] { return done(samples_); });
    }
    // Samples of one signal, in order.
    std::vector<models::Sample> of(models::SignalId id) const {
        std::vector<models::Sample> out;
        for (const auto& s : samples())
            if (s.signal == id) out.push_back(s);
        return out;
    }

  private:
    mutable std::mutex mutex_;
    std::condition_variable changed_;
    std::vector<models::Sample> samples_;
};

// Polls `done` every few milliseconds until it holds or `limit` passes (a bound on a
// hang, never a measurement); for conditions no sample announces, like counters.
inline bool eventually(const std::function<bool()>& done,
                       std::chrono::milliseconds limit = std::chrono::milliseconds(15000)) {
    const auto give_up = std::chrono::steady_clock::now() + limit;
    while (!done()) {
        if (std::chrono::steady_clock::now() > give_up) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
}

inline adapters::modbus::PointConfig point(
    std::string signal, models::SignalId id, adapters::modbus::Table table, int address,
    adapters::modbus::DataType type = adapters::modbus::DataType::UInt16) {
    adapters::modbus::PointConfig p;
    p.signal = std::move(signal);
    p.id = id;
    p.table = table;
    p.address = address;
    p.type = type;
    return p;
}

// A TCP line to 127.0.0.1:port with one device and one poll group, short timeouts.
inline adapters::modbus::LineConfig tcp_line(int port,
                                             std::vector<adapters::modbus::PointConfig> points,
                                             std::int64_t period_ns = 20'000'000) {
    adapters::modbus::LineConfig line;
    line.name = "test";
    line.transport = adapters::modbus::Transport::Tcp;
    line.host = "127.0.0.1";
    line.port = port;
    line.connect_timeout_ns = 1'000'000'000;
    adapters::modbus::DeviceConfig d;
    d.name = "plc";
    d.unit_id = 1;
    d.response_timeout_ns = 200'000'000;
    d.byte_timeout_ns = 100'000'000;
    d.uncertain_after = 2;
    d.bad_after = 4;
    d.backoff_min_ns = 20'000'000;
    d.backoff_max_ns = 200'000'000;
    d.polls.push_back({"fast", period_ns, std::move(points)});
    line.devices.push_back(std::move(d));
    return line;
}

inline bool has_quality(const std::vector<models::Sample>& s, models::SignalId id,
                        models::Quality q) {
    for (const auto& x : s)
        if (x.signal == id && x.quality == q) return true;
    return false;
}

inline std::size_t count_good(const std::vector<models::Sample>& s, models::SignalId id) {
    std::size_t n = 0;
    for (const auto& x : s) n += x.signal == id && x.quality.is_good();
    return n;
}

}  // namespace fovea::testing
