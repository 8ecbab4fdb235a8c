#include "runtime/ingest_queue.h"

#include <algorithm>

namespace fovea::runtime {

IngestQueue::IngestQueue(std::size_t capacity, bool resident) : capacity_(capacity) {
    if (resident) {
        pending_.resize(capacity_);  // written once, so that the pages are in use
        pending_.clear();
    } else {
        pending_.reserve(capacity_);
    }
}

std::size_t IngestQueue::offer(std::span<const models::Sample> batch) {
    std::size_t taken = 0;
    bool was_empty = false;
    {
        std::lock_guard lock(mutex_);
        if (!closed_) {
            was_empty = pending_.empty();
            taken = std::min(batch.size(), capacity_ - pending_.size());
            pending_.insert(pending_.end(), batch.begin(), batch.begin() + taken);
            high_water_ = std::max(high_water_, pending_.size());
        }
    }
    accepted_.fetch_add(taken, std::memory_order_relaxed);
    if (taken < batch.size()) dropped_.fetch_add(batch.size() - taken, std::memory_order_relaxed);
    if (taken > 0 && was_empty) data_.notify_one();
    return taken;
}

bool IngestQueue::push(std::span<const models::Sample> batch) {
    std::unique_lock lock(mutex_);
    while (!batch.empty()) {
        space_.wait(lock, [&] { return closed_ || pending_.size() < capacity_; });
        if (closed_) {
            dropped_.fetch_add(batch.size(), std::memory_order_relaxed);
            return false;
        }
        const bool was_empty = pending_.empty();
        const std::size_t taken = std::min(batch.size(), capacity_ - pending_.size());
        pending_.insert(pending_.end(), batch.begin(), batch.begin() + taken);
        high_water_ = std::max(high_water_, pending_.size());
        accepted_.fetch_add(taken, std::memory_order_relaxed);
        batch = batch.subspan(taken);
        if (was_empty) data_.notify_one();
    }
    return true;
}

bool IngestQueue::drain(std::vector<models::Sample>& out, std::chrono::nanoseconds timeout) {
    out.clear();
    {
        std::unique_lock lock(mutex_);
        if (pending_.empty()) {
            data_.wait_for(lock, timeout, [&] { return !pending_.empty() || closed_; });
            if (pending_.empty()) return false;
        }
        out.swap(pending_);
        if (pending_.capacity() < capacity_) pending_.reserve(capacity_);
    }
    space_.notify_all();
    return true;
}

void IngestQueue::close() {
    {
        std::lock_guard lock(mutex_);
        closed_ = true;
    }
    space_.notify_all();
    data_.notify_all();
}

bool IngestQueue::closed() const {
    std::lock_guard lock(mutex_);
    return closed_;
}

IngestStats IngestQueue::stats() const {
    std::lock_guard lock(mutex_);
    return {accepted_.load(std::memory_order_relaxed), dropped_.load(std::memory_order_relaxed),
            high_water_};
}

}  // namespace fovea::runtime
