#pragma once
// One immutable value handed from a writer thread to reader threads (the alarm snapshot,
// the DOI snapshot, the GUI's focus input): store() swaps in a new shared_ptr, load()
// copies the current one. The mutex is held only for the pointer copy (never while the
// value is built or used), and the old value is released outside it. (libstdc++ 12's
// std::atomic<std::shared_ptr> works, but ThreadSanitizer cannot see its internal lock and reports
// races; this is as cheap and checkable.) Thread contract: any thread.

#include <memory>
#include <mutex>
#include <utility>

namespace fovea::runtime {

template <class T>
class SnapshotSlot {
  public:
    explicit SnapshotSlot(std::shared_ptr<const T> value = {}) : value_(std::move(value)) {}

    void store(std::shared_ptr<const T> value) {
        {
            std::lock_guard lock(mutex_);
            value_.swap(value);
        }
        // `value` now holds the old snapshot; it is released here, outside the lock.
    }
    std::shared_ptr<const T> load() const {
        std::lock_guard lock(mutex_);
        return value_;
    }

  private:
    mutable std::mutex mutex_;
    std::shared_ptr<const T> value_;
};

}  // namespace fovea::runtime
