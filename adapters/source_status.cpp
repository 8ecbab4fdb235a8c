#include "adapters/source_status.h"

namespace fovea::adapters {

std::string_view to_string(LinkState s) {
    switch (s) {
        case LinkState::Stopped:
            return "stopped";
        case LinkState::Connecting:
            return "connecting";
        case LinkState::Up:
            return "up";
        case LinkState::Degraded:
            return "degraded";
        case LinkState::Down:
            return "down";
        case LinkState::Finished:
            return "finished";
    }
    return "invalid";
}

void SourceCounters::set_last_error(std::string message) {
    std::lock_guard lock(mutex_);
    last_error_ = std::move(message);
}

SourceStatus SourceCounters::snapshot() const {
    SourceStatus s;
    s.state = state();
    s.frames = frames_.load(std::memory_order_relaxed);
    s.samples = samples_.load(std::memory_order_relaxed);
    s.dropped = dropped_.load(std::memory_order_relaxed);
    s.errors = errors_.load(std::memory_order_relaxed);
    std::lock_guard lock(mutex_);
    s.last_error = last_error_;
    return s;
}

}  // namespace fovea::adapters
