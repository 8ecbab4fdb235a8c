#include "adapters/replay/pacer.h"

#include <algorithm>

namespace fovea::adapters::replay {

ReplayPacer::ReplayPacer(double speed) : speed_(speed) {}

std::int64_t ReplayPacer::data_at(clock::time_point wall) const {
    if (!anchored_) return 0;
    if (paused_ || speed_ == kFullSpeed) return std::max(anchor_data_, last_due_);
    const double elapsed = static_cast<double>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(wall - anchor_wall_).count());
    return anchor_data_ + static_cast<std::int64_t>(elapsed * speed_);
}

void ReplayPacer::reanchor(std::int64_t data_ns) {
    anchor_data_ = data_ns;
    anchor_wall_ = clock::now();
}

void ReplayPacer::set_speed(double speed) {
    {
        std::lock_guard lock(mutex_);
        if (anchored_) reanchor(std::max(data_at(clock::now()), last_due_));
        speed_ = speed;
    }
    changed_.notify_all();
}

void ReplayPacer::set_paused(bool paused) {
    {
        std::lock_guard lock(mutex_);
        if (paused == paused_) return;
        if (anchored_) reanchor(std::max(data_at(clock::now()), last_due_));
        paused_ = paused;
    }
    changed_.notify_all();
}

void ReplayPacer::fast_forward_to(std::int64_t data_ns) {
    {
        std::lock_guard lock(mutex_);
        fast_until_ = data_ns;
    }
    changed_.notify_all();
}

void ReplayPacer::fast_forward_to_offset(std::int64_t offset_ns) {
    {
        std::lock_guard lock(mutex_);
        if (anchored_)
            fast_until_ = start_ + offset_ns;
        else
            fast_offset_ = offset_ns;
    }
    changed_.notify_all();
}

void ReplayPacer::pause_at(std::int64_t data_ns) {
    {
        std::lock_guard lock(mutex_);
        pause_after_ = data_ns;
    }
    changed_.notify_all();
}

void ReplayPacer::pause_at_offset(std::int64_t offset_ns) {
    {
        std::lock_guard lock(mutex_);
        if (anchored_)
            pause_after_ = start_ + offset_ns;
        else
            pause_offset_ = offset_ns;
    }
    changed_.notify_all();
}

std::optional<std::int64_t> ReplayPacer::start() const {
    std::lock_guard lock(mutex_);
    if (!anchored_) return std::nullopt;
    return start_;
}

void ReplayPacer::interrupt() {
    changed_.notify_all();
}

double ReplayPacer::speed() const {
    std::lock_guard lock(mutex_);
    return speed_;
}

bool ReplayPacer::paused() const {
    std::lock_guard lock(mutex_);
    return paused_;
}

std::optional<std::int64_t> ReplayPacer::data_time_now() const {
    std::lock_guard lock(mutex_);
    if (!anchored_ || (speed_ == kFullSpeed && !paused_)) return std::nullopt;
    return data_at(clock::now());
}

void ReplayPacer::on_pause(std::function<void()> callback) {
    std::lock_guard lock(mutex_);
    on_pause_ = std::move(callback);
}

bool ReplayPacer::due(std::int64_t t_ns) {
    bool paused_now = false;
    bool is_due = false;
    std::function<void()> on_pause;
    {
        std::lock_guard lock(mutex_);
        is_due = due_locked(t_ns, paused_now);
        if (paused_now) on_pause = on_pause_;
    }
    if (on_pause) on_pause();
    return is_due;
}

bool ReplayPacer::due_locked(std::int64_t t_ns, bool& paused_now) {
    if (!anchored_) {
        anchored_ = true;
        start_ = t_ns;
        reanchor(t_ns);
        if (pause_offset_) pause_after_ = t_ns + *pause_offset_;
        if (fast_offset_) fast_until_ = t_ns + *fast_offset_;
    }
    if (t_ns <= fast_until_) {
        last_due_ = std::max(last_due_, t_ns);
        return true;
    }
    if (fast_until_ != kNever) {
        // The seek target is reached: the pace starts again from the target itself, so
        // a gap in the log after it passes at the pace, as it would have without a seek.
        reanchor(std::max(fast_until_, last_due_));
        fast_until_ = kNever;
    }
    if (t_ns > pause_after_) {
        reanchor(std::max(pause_after_, last_due_));
        pause_after_ = std::numeric_limits<std::int64_t>::max();
        paused_ = true;
        paused_now = true;
    }
    if (paused_) return false;
    if (speed_ == kFullSpeed || t_ns <= data_at(clock::now())) {
        last_due_ = std::max(last_due_, t_ns);
        return true;
    }
    return false;
}

bool ReplayPacer::wait_until_due(std::int64_t t_ns, const std::atomic<bool>& stop,
                                 const std::function<void(std::int64_t)>& reached) {
    std::int64_t told = kNever;
    while (!stop.load(std::memory_order_relaxed)) {
        if (due(t_ns)) return true;
        std::unique_lock lock(mutex_);
        if (reached && anchored_) {
            const std::int64_t at = std::min(data_at(clock::now()), t_ns - 1);
            if (at > told) {
                told = at;
                lock.unlock();  // the callback pushes into the engine's queue
                reached(at);
                lock.lock();
            }
        }
        std::chrono::nanoseconds wait{std::chrono::milliseconds(20)};
        if (!paused_ && speed_ > 0) {
            const auto gap = static_cast<double>(t_ns - data_at(clock::now())) / speed_;
            wait = std::clamp(std::chrono::nanoseconds(static_cast<std::int64_t>(gap)),
                              std::chrono::nanoseconds(0),
                              std::chrono::nanoseconds(std::chrono::milliseconds(20)));
        }
        changed_.wait_for(lock, wait);
    }
    return false;
}

}  // namespace fovea::adapters::replay
