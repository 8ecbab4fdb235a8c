#pragma once
// Polls the devices of one TCP connection or serial line on its own thread and pushes
// their values, with data quality, into the sink. Listen-only: it never writes unless a
// write of a register marked writable is explicitly requested, and journals every
// request (adapters/modbus/write_log.h).
//
// Samples are stamped with the wall time the reply arrived (ns since the Unix epoch,
// like LiveClock). A failed poll publishes, per the request's RequestHealth, samples that
// carry the new quality: Uncertain ones repeat the last good value, Bad ones are NaN.
//
// Thread contract: start(), stop() from the owning thread; status(), stats(), writes()
// and request_write() from any thread. The libmodbus context lives and dies on the
// poller thread. stop() returns once the request in flight ends: within a response or
// connect timeout, or the few response timeouts a serial line's drain may take.

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "adapters/modbus/config.h"
#include "adapters/modbus/health.h"
#include "adapters/modbus/register_map.h"
#include "adapters/modbus/write_log.h"
#include "adapters/source.h"
#include "models/expected.h"

namespace fovea::adapters::modbus {

namespace detail {
class Client;
}

// What a Modbus line counts beyond SourceStatus (where frames are the requests sent,
// errors the failed requests and connects). The counters here are one consistent
// snapshot: polls is the sum of the five outcomes.
struct ModbusStats {
    std::uint64_t polls = 0;  // requests sent
    std::uint64_t ok = 0;     // well-formed replies with the requested count
    std::uint64_t timeouts = 0;
    std::uint64_t exceptions = 0;   // exception replies (counted per code below)
    std::uint64_t malformed = 0;    // lies: wrong echo, wrong count, CRC, stray bytes
    std::uint64_t link_losses = 0;  // connection reset, refused, port gone
    std::uint64_t connects = 0;     // successful (re)connections
    std::uint64_t connect_failures = 0;
    std::uint64_t skipped_cycles = 0;   // poll cycles missed because the line was too slow
    std::uint64_t bytes_discarded = 0;  // serial bytes drained after a timeout
    std::uint64_t out_of_range = 0;     // enumeration values outside their table
    std::uint64_t sensor_failures = 0;  // non-finite floats
    std::uint64_t writes = 0, writes_refused = 0, writes_failed = 0;
    std::array<std::uint64_t, 16> exception_codes{};  // by code (index 0: codes above 15)
};

class ModbusSource final : public Source {
  public:
    // `config` must have passed check_device() for every device, and every point an id.
    explicit ModbusSource(LineConfig config);
    ~ModbusSource() override;

    std::string_view name() const override { return config_.name; }
    void start(models::SampleSink& sink) override;
    void stop() override;
    SourceStatus status() const override;
    ModbusStats stats() const;
    const LineConfig& config() const { return config_; }

    // Asks for `value` (physical units) to be written to the register that feeds `signal`.
    // Refused (and journalled as refused) unless that register is marked writable and the
    // value fits its type. An accepted write is carried out by the poller thread before its
    // next poll and journalled with its outcome. Returns the number of the accepted write
    // (1, 2, ...); a refusal returns why.
    models::Expected<std::uint64_t, std::string> request_write(std::string_view signal,
                                                               double value, std::string origin);
    std::vector<WriteRecord> writes() const;

  private:
    struct RequestState;
    struct GroupState;
    struct PendingWrite;
    struct PointRef {
        int device, group, point;
    };

    void run(models::SampleSink& sink);
    bool reconnect(detail::Client& client, std::vector<models::Sample>& batch);
    void poll_group(detail::Client& client, GroupState& g, std::vector<models::Sample>& batch);
    void publish(GroupState& g, RequestState& r, const PollResult& result, std::int64_t t_ns,
                 std::vector<models::Sample>& batch);
    void link_lost(detail::Client& client, const std::string& why,
                   std::vector<models::Sample>& batch);
    void run_writes(detail::Client& client);
    void deliver(models::SampleSink& sink, std::vector<models::Sample>& batch);
    bool wait_until(std::int64_t steady_ns);  // false: stop requested
    bool stopping() const;
    const PointConfig& point(const PointRef& r) const;

    const LineConfig config_;
    std::vector<GroupState> groups_;
    std::map<std::string, PointRef, std::less<>> by_signal_;
    std::vector<std::unique_ptr<WriteLog>> write_logs_;  // one per device

    std::thread thread_;
    mutable std::mutex mutex_;  // guards the members below, and wakes the poller
    std::condition_variable wake_;
    bool stop_requested_ = false;
    std::deque<PendingWrite> pending_writes_;
    ModbusStats stats_;
    SourceCounters status_;
    std::int64_t reconnect_at_ = 0;  // poller thread only
    std::unique_ptr<Backoff> link_backoff_;
};

}  // namespace fovea::adapters::modbus
