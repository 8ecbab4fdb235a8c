#pragma once
// The pace of a replay: data time runs `speed` times faster than wall time from an
// anchor, or as fast as the sink takes it (speed 0). The timeline controls it while
// the replay runs: pause, speed changes and fast-forward (a seek ahead). Every change
// re-anchors at the data time reached, so the replay never jumps or rushes to catch up.
// Thread contract: the controls and data_time_now() from any thread; wait_until_due()
// from the replaying source's thread only.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>

namespace fovea::adapters::replay {

class ReplayPacer {
  public:
    static constexpr double kFullSpeed = 0.0;

    explicit ReplayPacer(double speed = 1.0);

    void set_speed(double speed);  // kFullSpeed: as fast as possible
    void set_paused(bool paused);
    // Deliver as fast as possible up to and including `data_ns`, then resume the pace
    // from there (paused stays paused): a replay at a time has shown what happened then.
    void fast_forward_to(std::int64_t data_ns);
    // The same, `offset_ns` after the first sample's data time (a replay whose outputs
    // start at --from: what comes before only builds up the state, at once).
    void fast_forward_to_offset(std::int64_t offset_ns);
    // Deliver up to and including `data_ns`, then pause (a headless render at a data time,
    // a replay that stops at the end of a range).
    void pause_at(std::int64_t data_ns);
    // The same, `offset_ns` after the first sample's data time ("75 s into the log").
    void pause_at_offset(std::int64_t offset_ns);
    // Before the replay starts: `callback` runs on the source's thread, outside the
    // pacer's lock, when a pause_at() point is reached, so a caller waiting for the
    // pause (a headless render) is woken instead of polling paused(). Must not block.
    void on_pause(std::function<void()> callback);
    // The data time of the first sample, once it was seen.
    std::optional<std::int64_t> start() const;
    // Wakes a waiting source so it can see its stop flag.
    void interrupt();

    double speed() const;
    bool paused() const;
    // The data time the replay is at now (the scaled clock; while paused, where it
    // stopped), nullopt before the first sample or at full speed.
    std::optional<std::int64_t> data_time_now() const;

    // Source thread: whether the sample at data time `t_ns` may go out now; if not, how
    // long to wait at most (the caller flushes what it holds, then calls wait_until_due).
    bool due(std::int64_t t_ns);
    // Blocks until `t_ns` is due, the pace changes, or `stop` is set. Returns !stop.
    // While it waits, `reached(t)` (when given) hears how far the replay has got, below
    // t_ns and rising, so the source can tell the engine that nothing earlier follows
    // (models::kDataTimeMark): a paused replay then shows what is due at its time.
    bool wait_until_due(std::int64_t t_ns, const std::atomic<bool>& stop,
                        const std::function<void(std::int64_t)>& reached = {});

  private:
    using clock = std::chrono::steady_clock;
    std::int64_t data_at(clock::time_point wall) const;  // mutex held
    void reanchor(std::int64_t data_ns);                 // mutex held
    // due() with the mutex held; `paused_now` tells that a pause_at() point was reached.
    bool due_locked(std::int64_t t_ns, bool& paused_now);

    mutable std::mutex mutex_;
    std::condition_variable changed_;
    std::function<void()> on_pause_;
    double speed_;
    bool paused_ = false;
    bool anchored_ = false;
    std::int64_t anchor_data_ = 0;
    clock::time_point anchor_wall_{};
    static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::min();
    std::int64_t fast_until_ = kNever;
    std::int64_t pause_after_ = std::numeric_limits<std::int64_t>::max();
    std::optional<std::int64_t> pause_offset_;  // pause_at_offset() before the first sample
    std::optional<std::int64_t> fast_offset_;   // fast_forward_to_offset() before it
    std::int64_t start_ = 0;
    std::int64_t last_due_ = 0;  // data time of the last sample let through
};

}  // namespace fovea::adapters::replay
