#pragma once
// The bounded multi-producer, single-consumer queue between adapters and the engine.
// Producers append whole batches under a short lock; the engine takes everything
// pending in one swap, so the lock is held O(1) per batch on either side and no
// allocation happens once both buffers have grown to capacity.
// Thread contract: offer()/push()/close() from any thread; drain() from the engine
// thread only.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <vector>

#include "models/sample_sink.h"

namespace fovea::runtime {

struct IngestStats {
    std::uint64_t accepted = 0;  // samples that entered the queue
    std::uint64_t dropped = 0;   // samples refused because the queue was full or closed
    std::size_t high_water = 0;  // largest number pending at once
};

class IngestQueue final : public models::SampleSink {
  public:
    // `resident`: both of its buffers (the pending one and the one the engine drains
    // into and hands back) are zeroed to capacity now, so their memory is in use from
    // the start (models::HistoryPolicy::resident says why).
    explicit IngestQueue(std::size_t capacity, bool resident = false);

    std::size_t offer(std::span<const models::Sample> batch) override;
    bool push(std::span<const models::Sample> batch) override;

    // Moves every pending sample into `out` (cleared first), waiting up to `timeout`
    // for the first one. Returns false when nothing came.
    bool drain(std::vector<models::Sample>& out, std::chrono::nanoseconds timeout);
    // After close(), offer() and push() refuse everything (counted as dropped) and
    // waiting producers wake up; drain() still returns what was accepted before.
    void close();
    bool closed() const;

    IngestStats stats() const;
    std::size_t capacity() const { return capacity_; }

  private:
    const std::size_t capacity_;
    mutable std::mutex mutex_;
    std::condition_variable space_;  // producers wait here in push()
    std::condition_variable data_;   // the engine waits here in drain()
    std::vector<models::Sample> pending_;
    bool closed_ = false;
    std::size_t high_water_ = 0;
    std::atomic<std::uint64_t> accepted_{0};
    std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace fovea::runtime
