#pragma once
// Where the engine thread gets `now` from. Logic never reads a clock itself: the
// engine thread asks its Clock once per step and passes the time in.
// Thread contract: now_ns() from the engine thread; ReplayClock's controls from any thread.

#include <atomic>
#include <cstdint>
#include <limits>

namespace fovea::runtime {

// Returned by a clock that follows the data: time advances only with samples.
inline constexpr std::int64_t kDataDriven = std::numeric_limits<std::int64_t>::min();

class Clock {
  public:
    virtual ~Clock() = default;
    // Data time now, in ns on the same scale as Sample::t_ns; kDataDriven when time
    // should advance only with the data itself (replay at full speed).
    virtual std::int64_t now_ns() const = 0;
};

// Live sources stamp samples with the system clock (SocketCAN's SO_TIMESTAMPNS, Modbus
// poll time), so live data time is wall time since the Unix epoch.
class LiveClock final : public Clock {
  public:
    std::int64_t now_ns() const override;
};

// A monotonic clock whose zero is the moment it was made: the data time of a simulated
// vehicle running in real time (its scenario starts at t = 0).
class SessionClock final : public Clock {
  public:
    SessionClock();
    std::int64_t now_ns() const override;

  private:
    std::int64_t origin_ns_;
};

// Replay: data time runs at `speed` times wall time from an anchor, or follows the data
// alone at full speed. Pausing freezes it; seek() moves the anchor.
class ReplayClock final : public Clock {
  public:
    static constexpr double kFullSpeed = 0.0;

    ReplayClock(std::int64_t start_data_ns, double speed);
    std::int64_t now_ns() const override;

    void set_speed(double speed);  // kFullSpeed for as fast as possible
    void pause(bool paused);
    void seek(std::int64_t data_ns);
    double speed() const { return speed_.load(); }
    bool paused() const { return paused_.load(); }

  private:
    std::int64_t data_at_wall(std::int64_t wall_ns) const;
    static std::int64_t wall_now();

    std::atomic<std::int64_t> anchor_data_ns_;
    std::atomic<std::int64_t> anchor_wall_ns_;
    std::atomic<double> speed_;
    std::atomic<bool> paused_{false};
};

}  // namespace fovea::runtime
