#pragma once
// A counter one thread writes and any thread reads, which copies as its value: an
// engine's state (runtime/engine.h) holds its counters in the struct it copies whole into
// a checkpoint, and std::atomic does not copy.
// Thread contract: add() and the copies from the one writer thread; get() from any thread.

#include <atomic>
#include <cstdint>

namespace fovea::runtime::detail {

class RelaxedCounter {
  public:
    RelaxedCounter() = default;
    RelaxedCounter(const RelaxedCounter& other) : value_(other.get()) {}
    RelaxedCounter& operator=(const RelaxedCounter& other) {
        value_.store(other.get(), std::memory_order_relaxed);
        return *this;
    }

    std::uint64_t get() const { return value_.load(std::memory_order_relaxed); }
    // One writer: a plain load and store, no read-modify-write.
    void add(std::uint64_t n) { value_.store(get() + n, std::memory_order_relaxed); }

  private:
    std::atomic<std::uint64_t> value_{0};
};

}  // namespace fovea::runtime::detail
