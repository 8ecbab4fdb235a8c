#include "instruments/sdof/detail/worker_pool.h"

#include <chrono>

namespace fovea::instruments::sdof::detail {

namespace {
// How long a waiting thread spins before it sleeps: longer than a frame's gaps between
// loops, far shorter than the gaps between frames.
constexpr auto kSpin = std::chrono::microseconds(200);

template <class Done>
bool spin_until(Done done) {
    const auto until = std::chrono::steady_clock::now() + kSpin;
    for (int i = 0;; ++i) {
        if (done()) return true;
        if ((i & 63) == 63 && std::chrono::steady_clock::now() > until) return false;
#if defined(__x86_64__)
        __builtin_ia32_pause();
#endif
    }
}
}  // namespace

WorkerPool::WorkerPool(int threads) {
    for (int w = 1; w < threads; ++w) workers_.emplace_back([this, w] { work(w); });
}

WorkerPool::~WorkerPool() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
}

void WorkerPool::run(std::size_t count, const std::function<void(std::size_t, int)>& fn) {
    if (count == 0) return;
    if (workers_.empty() || count == 1) {
        for (std::size_t u = 0; u < count; ++u) fn(u, 0);
        return;
    }
    {
        std::lock_guard lock(mutex_);
        job_ = &fn;
        count_ = count;
        next_ = 0;
        finished_ = 0;
        ++generation_;
    }
    wake_.notify_all();
    drain(0);
    spin_until([&] { return finished_.load(std::memory_order_acquire) == count; });
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return finished_ == count_; });
    job_ = nullptr;
}

void WorkerPool::work(int worker) {
    std::uint64_t seen = 0;
    for (;;) {
        spin_until([&] { return generation_.load(std::memory_order_acquire) != seen; });
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
            if (stopping_) return;
            seen = generation_;
        }
        drain(worker);
    }
}

void WorkerPool::drain(int worker) {
    std::unique_lock lock(mutex_);
    while (job_ && next_ < count_) {
        const std::size_t unit = next_++;
        const auto* job = job_;
        lock.unlock();
        (*job)(unit, worker);
        lock.lock();
        if (++finished_ == count_) done_.notify_one();
    }
}

}  // namespace fovea::instruments::sdof::detail
