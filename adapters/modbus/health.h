#pragma once
// What the outcome of each poll means for the quality of the values it reads, how long
// to wait before reconnecting, and when each poll group is due. The poller's thread
// feeds these with what happened and the time; they never read a clock.
// Thread contract: plain values, owned by one poller thread.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "adapters/modbus/config.h"
#include "models/quality.h"

namespace fovea::adapters::modbus {

enum class Outcome : std::uint8_t {
    Ok,
    Timeout,    // no (complete) reply in time
    Exception,  // the device answered with an exception code
    Malformed,  // the device lied: wrong function echo, wrong count, bad CRC, stray bytes
    LinkLost,   // connection refused, reset or closed; serial port gone
};
std::string_view to_string(Outcome o);

struct PollResult {
    Outcome outcome = Outcome::Ok;
    int exception = 0;    // Outcome::Exception: the code (MODBUS Application Protocol §7)
    std::string message;  // what went wrong, for the log (libmodbus' words or ours)
};

// §7 exception codes as data quality: the map does not match the device (1 illegal
// function, 2 illegal data address, 3 illegal data value) is a configuration error;
// busy and acknowledge (5, 6) are transient; a gateway that cannot reach its target
// (10, 11) means no communication; everything else is a device failure.
models::Quality quality_for_exception(int code);

// The health of one request (and so of every point it reads). Successful polls always
// publish (Good: the values themselves); a failed one publishes only when the quality it
// implies differs from the last one published:
//   timeouts: nothing until `uncertain_after` in a row, then Uncertain/last_usable, then
//             Bad/no_communication from `bad_after` on;
//   exceptions: quality_for_exception(); a malformed reply: Bad/device_failure;
//   a lost link: Bad/no_communication.
class RequestHealth {
  public:
    std::optional<models::Quality> on_result(const PollResult& result, const DeviceConfig& device);
    int missed() const { return missed_; }
    // The quality the points last got (Good before anything happened).
    models::Quality quality() const { return published_; }

  private:
    int missed_ = 0;
    models::Quality published_ = models::Quality::good();
};

// Exponential backoff: min, 2·min, 4·min ... capped at max.
class Backoff {
  public:
    Backoff(std::int64_t min_ns, std::int64_t max_ns) : min_(min_ns), max_(max_ns), next_(min_ns) {}
    // The wait to use now; doubles the next one.
    std::int64_t next();
    void reset() { next_ = min_; }

  private:
    std::int64_t min_, max_, next_;
};

// When each poll group is due. A group that could not run in time (a slow line) skips
// the cycles it missed instead of bursting to catch up; those are counted.
class PollSchedule {
  public:
    // Returns the entry's index; the first run is due at `first_due_ns`.
    int add(std::int64_t period_ns, std::int64_t first_due_ns);
    std::size_t size() const { return entries_.size(); }
    // The entry due first (ties: the one added first).
    int next() const;
    std::int64_t due(int entry) const { return entries_[entry].due; }
    // The entry ran and finished at `now_ns`: it is due again one period after its last
    // due time, or at the first period boundary after now. Returns the cycles skipped.
    std::int64_t completed(int entry, std::int64_t now_ns);
    // Not before `until_ns` (a device backing off).
    void defer(int entry, std::int64_t until_ns);
    std::int64_t skipped() const { return skipped_; }

  private:
    struct Entry {
        std::int64_t period, due;
    };
    std::vector<Entry> entries_;
    std::int64_t skipped_ = 0;
};

}  // namespace fovea::adapters::modbus
