#include "runtime/clock.h"

#include <chrono>

namespace fovea::runtime {

namespace {
std::int64_t steady_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}
}  // namespace

std::int64_t LiveClock::now_ns() const {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
}

SessionClock::SessionClock() : origin_ns_(steady_ns()) {}

std::int64_t SessionClock::now_ns() const {
    return steady_ns() - origin_ns_;
}

ReplayClock::ReplayClock(std::int64_t start_data_ns, double speed)
    : anchor_data_ns_(start_data_ns), anchor_wall_ns_(wall_now()), speed_(speed) {}

std::int64_t ReplayClock::wall_now() {
    return steady_ns();
}

std::int64_t ReplayClock::data_at_wall(std::int64_t wall_ns) const {
    const double elapsed = static_cast<double>(wall_ns - anchor_wall_ns_.load());
    return anchor_data_ns_.load() + static_cast<std::int64_t>(elapsed * speed_.load());
}

std::int64_t ReplayClock::now_ns() const {
    if (speed_.load() == kFullSpeed) return kDataDriven;
    if (paused_.load()) return anchor_data_ns_.load();
    return data_at_wall(wall_now());
}

void ReplayClock::set_speed(double speed) {
    // Re-anchor so the data time does not jump when the speed changes.
    const std::int64_t wall = wall_now();
    if (speed_.load() != kFullSpeed && !paused_.load()) anchor_data_ns_.store(data_at_wall(wall));
    anchor_wall_ns_.store(wall);
    speed_.store(speed);
}

void ReplayClock::pause(bool paused) {
    const std::int64_t wall = wall_now();
    if (paused && !paused_.load() && speed_.load() != kFullSpeed)
        anchor_data_ns_.store(data_at_wall(wall));
    anchor_wall_ns_.store(wall);
    paused_.store(paused);
}

void ReplayClock::seek(std::int64_t data_ns) {
    anchor_data_ns_.store(data_ns);
    anchor_wall_ns_.store(wall_now());
}

}  // namespace fovea::runtime
