#pragma once
// A fixed set of threads that run one parallel loop at a time: run(count, fn) calls
// fn(unit, worker) for every unit in [0, count), handing units out one at a time from a
// shared counter (units are coarse, tens of microseconds, so a mutex costs nothing),
// and returns when all are done. The calling thread is worker 0 and works
// too, so a pool of one thread starts no thread at all. A compositor runs a few loops
// per frame, each a fraction of a millisecond: waiting threads spin for a moment
// before they sleep, since waking a sleeping thread can take as long as the loop.
// Thread contract: run() from one thread at a time (the owner); fn runs on the pool's
// threads and must not call run().

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace fovea::instruments::sdof::detail {

class WorkerPool {
  public:
    explicit WorkerPool(int threads);
    ~WorkerPool();
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    int threads() const { return static_cast<int>(workers_.size()) + 1; }
    void run(std::size_t count, const std::function<void(std::size_t unit, int worker)>& fn);

  private:
    void work(int worker);
    void drain(int worker);

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::condition_variable done_;
    const std::function<void(std::size_t, int)>* job_ = nullptr;  // guarded by mutex_
    std::size_t count_ = 0;
    std::size_t next_ = 0;                       // next unit to hand out; guarded by mutex_
    std::atomic<std::size_t> finished_ = 0;      // units done; written under mutex_
    std::atomic<std::uint64_t> generation_ = 0;  // written under mutex_
    bool stopping_ = false;
};

}  // namespace fovea::instruments::sdof::detail
