#include "models/parallel.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

namespace fovea::models {

namespace {

// How long a waiting thread spins before it sleeps: longer than a frame's gaps between
// the compositor's loops, far shorter than the gaps between frames.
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

// One call of run(), on its caller's stack.
struct Job {
    Job(const std::function<void(std::size_t, int)>& f, std::size_t n, int most_helpers)
        : fn(f), count(n), max_helpers(most_helpers) {}

    void drain(int worker) {
        for (std::size_t u = next.fetch_add(1, std::memory_order_relaxed); u < count;
             u = next.fetch_add(1, std::memory_order_relaxed))
            fn(u, worker);
    }

    const std::function<void(std::size_t, int)>& fn;
    const std::size_t count;
    const int max_helpers;
    std::atomic<std::size_t> next{0};  // the next unit to hand out
    int helpers = 0;                   // workers that joined (their worker numbers); pool mutex
    std::atomic<int> inside{0};        // workers still on the job; written under the pool mutex
};

}  // namespace

struct ThreadPool::State {
    std::mutex mutex;
    std::condition_variable wake;            // workers: a job takes helpers, or stopping
    std::condition_variable finished;        // callers: a worker left a job
    std::deque<Job*> open;                   // jobs that still take helpers, oldest first
    std::atomic<std::size_t> open_count{0};  // open.size() for spinning workers; under mutex
    std::vector<std::thread> threads;
    bool stopping = false;
    // Each spinning thread keeps a core from the threads that work, so at most this
    // many workers spin at once (the rest sleep at once).
    const int spin_limit = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) - 1);
    std::atomic<int> spinning{0};

    void set_open_count() { open_count.store(open.size(), std::memory_order_release); }
    void work();
};

void ThreadPool::State::work() {
    for (;;) {
        if (spinning.fetch_add(1, std::memory_order_relaxed) < spin_limit)
            spin_until([&] { return open_count.load(std::memory_order_acquire) > 0; });
        spinning.fetch_sub(1, std::memory_order_relaxed);
        Job* job = nullptr;
        int worker = 0;
        {
            std::unique_lock lock(mutex);
            wake.wait(lock, [&] { return stopping || !open.empty(); });
            if (stopping) return;
            job = open.front();
            worker = ++job->helpers;
            if (job->helpers == job->max_helpers) {
                open.pop_front();
                set_open_count();
            }
            job->inside.fetch_add(1, std::memory_order_relaxed);
        }
        job->drain(worker);
        {
            std::lock_guard lock(mutex);
            // The last touch of the job: once `inside` is 0 its caller may return.
            job->inside.fetch_sub(1, std::memory_order_release);
        }
        finished.notify_all();
    }
}

ThreadPool::ThreadPool() : state_(std::make_unique<State>()) {}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard lock(state_->mutex);
        state_->stopping = true;
    }
    state_->wake.notify_all();
    for (std::thread& t : state_->threads) t.join();
}

int ThreadPool::workers() const {
    std::lock_guard lock(state_->mutex);
    return static_cast<int>(state_->threads.size());
}

ThreadPool& ThreadPool::shared() {
    static ThreadPool* const pool = new ThreadPool;
    return *pool;
}

void ThreadPool::run(std::size_t count, int max_threads,
                     const std::function<void(std::size_t, int)>& fn) {
    if (count == 0) return;
    const int helpers = static_cast<int>(std::min<std::size_t>(
        static_cast<std::size_t>(std::clamp(max_threads, 1, kMaxThreads) - 1), count - 1));
    if (helpers == 0) {
        for (std::size_t u = 0; u < count; ++u) fn(u, 0);
        return;
    }
    State& s = *state_;
    Job job(fn, count, helpers);
    {
        std::lock_guard lock(s.mutex);
        while (static_cast<int>(s.threads.size()) < helpers)
            s.threads.emplace_back([&s] { s.work(); });
        s.open.push_back(&job);
        s.set_open_count();
    }
    for (int i = 0; i < helpers; ++i) s.wake.notify_one();
    job.drain(0);
    {
        std::lock_guard lock(s.mutex);
        // No worker joins from here on; those that did finish their units and leave.
        if (const auto it = std::find(s.open.begin(), s.open.end(), &job); it != s.open.end()) {
            s.open.erase(it);
            s.set_open_count();
        }
    }
    if (spin_until([&] { return job.inside.load(std::memory_order_acquire) == 0; })) return;
    std::unique_lock lock(s.mutex);
    s.finished.wait(lock, [&] { return job.inside.load(std::memory_order_relaxed) == 0; });
}

}  // namespace fovea::models
