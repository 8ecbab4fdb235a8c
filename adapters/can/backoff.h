#pragma once
// Retry delays for reopening a lost interface: first `initial`, then doubling up to
// `maximum`; reset() after a success. No clock inside: the caller waits the delays.
// Thread contract: one thread (the bus's).

#include <algorithm>
#include <chrono>

namespace fovea::adapters::can {

class Backoff {
  public:
    using Duration = std::chrono::nanoseconds;
    Backoff(Duration initial, Duration maximum)
        : initial_(initial), maximum_(std::max(initial, maximum)) {}

    // The delay before the next attempt; each call doubles the following one.
    Duration next() {
        const Duration d = current_.count() == 0 ? initial_ : current_;
        current_ = std::min(maximum_, d * 2);
        ++attempts_;
        return d;
    }
    void reset() {
        current_ = Duration{0};
        attempts_ = 0;
    }
    // Attempts since the last reset().
    unsigned attempts() const { return attempts_; }

  private:
    Duration initial_, maximum_;
    Duration current_{0};
    unsigned attempts_ = 0;
};

}  // namespace fovea::adapters::can
