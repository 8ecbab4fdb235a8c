#pragma once
// One pool of worker threads for every parallel loop of the process (the volume
// renderer and its preparation, the phantom, the SDOF compositor and tile painters),
// started as loops first ask for threads and kept, so that no render starts a thread.
//
//   models::parallel_for(count, max_threads, [&](std::size_t unit, int worker) { ... });
//
// calls fn(unit, worker) for every unit in [0, count) on at most `max_threads` threads,
// the calling thread included (it works too, as worker 0), and returns when all are
// done. `worker` is in [0, max_threads) and no two threads of one loop share it, so it
// can index per-thread scratch. Which thread gets which unit is not fixed: a result
// must depend only on the unit, never on the worker, so that pictures do not change
// with the thread count. Units are handed out one at a time: make them coarse (tens of
// microseconds or more).
//
// Several threads may run loops at once; a loop gets the workers that are free (at
// worst none: its caller then does every unit), so asking for threads means "at most".
// fn may itself run a loop (its caller works on it, so it always ends). A loop lasts a
// fraction of a millisecond in the compositor: waiting threads spin for a moment before
// they sleep, since waking a sleeping thread can take as long as the loop.
// Thread contract: any thread; fn runs on the caller's and the pool's threads and must
// not throw.

#include <cstddef>
#include <functional>
#include <memory>

namespace fovea::models {

class ThreadPool {
  public:
    // The most threads one loop can have (the caller and 255 workers).
    static constexpr int kMaxThreads = 256;

    // Starts no thread: workers start when a loop first wants them.
    ThreadPool();
    // Joins the workers; no loop may be running.
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    void run(std::size_t count, int max_threads,
             const std::function<void(std::size_t unit, int worker)>& fn);
    // Workers started so far.
    int workers() const;

    // The pool parallel_for() uses, made on first use and never destroyed (threads that
    // still run loops while static objects are destroyed at exit must find it).
    static ThreadPool& shared();

  private:
    struct State;
    std::unique_ptr<State> state_;
};

inline void parallel_for(std::size_t count, int max_threads,
                         const std::function<void(std::size_t unit, int worker)>& fn) {
    ThreadPool::shared().run(count, max_threads, fn);
}

}  // namespace fovea::models
