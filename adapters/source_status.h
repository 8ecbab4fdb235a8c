#pragma once
// What every source (SocketCAN, log replay, simulator, Modbus, sample log) reports
// through Source::status(): its link state and the counters all sources share.
// What only one kind of source counts stays with it (SocketCanStats, LogSourceStats,
// ModbusStats). SourceCounters is how a source's own thread publishes the shared part.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>

namespace fovea::adapters {

enum class LinkState : std::uint8_t { Stopped, Connecting, Up, Degraded, Down, Finished };
std::string_view to_string(LinkState s);

struct SourceStatus {
    LinkState state = LinkState::Stopped;
    std::uint64_t frames = 0;   // frames, polls or log lines read
    std::uint64_t samples = 0;  // samples handed to the sink
    std::uint64_t dropped = 0;  // samples the sink refused, plus what the source itself lost
    std::uint64_t errors = 0;   // I/O errors, malformed input
    std::string last_error;     // empty when none
};

// A source's SourceStatus while it runs.
// Thread contract: any thread writes and reads; counters are relaxed atomics (each is
// exact, a snapshot of several is not a transaction), the last error is under a lock.
class SourceCounters {
  public:
    void set_state(LinkState s) { state_.store(s, std::memory_order_relaxed); }
    LinkState state() const { return state_.load(std::memory_order_relaxed); }
    void add_frames(std::uint64_t n = 1) { frames_.fetch_add(n, std::memory_order_relaxed); }
    void add_samples(std::uint64_t n) { samples_.fetch_add(n, std::memory_order_relaxed); }
    void add_dropped(std::uint64_t n) { dropped_.fetch_add(n, std::memory_order_relaxed); }
    void add_errors(std::uint64_t n = 1) { errors_.fetch_add(n, std::memory_order_relaxed); }
    void set_last_error(std::string message);

    SourceStatus snapshot() const;

  private:
    std::atomic<LinkState> state_{LinkState::Stopped};
    std::atomic<std::uint64_t> frames_{0}, samples_{0}, dropped_{0}, errors_{0};
    mutable std::mutex mutex_;  // guards last_error_
    std::string last_error_;
};

}  // namespace fovea::adapters
