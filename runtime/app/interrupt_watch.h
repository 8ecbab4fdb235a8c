#pragma once
// Ctrl-C (SIGINT) and SIGTERM while a headless command runs. The handler only writes a
// byte to a pipe, which is what a signal handler may do; a thread of the watch reads it
// and calls `on_interrupt` as ordinary code, so it may take locks (wake a
// Session::wait_finished). One watch at a time.
// Thread contract: construct and destroy on the command's thread; interrupted() from
// any thread.

#include <atomic>
#include <csignal>
#include <functional>
#include <thread>

namespace fovea::runtime::app {

class InterruptWatch {
  public:
    explicit InterruptWatch(std::function<void()> on_interrupt);
    // Puts the previous handlers back.
    ~InterruptWatch();
    InterruptWatch(const InterruptWatch&) = delete;
    InterruptWatch& operator=(const InterruptWatch&) = delete;

    bool interrupted() const { return interrupted_.load(); }

  private:
    void watch();

    std::function<void()> on_interrupt_;
    std::atomic<bool> interrupted_{false};
    int pipe_[2] = {-1, -1};
    struct sigaction previous_int_ {};
    struct sigaction previous_term_ {};
    std::thread thread_;
};

}  // namespace fovea::runtime::app
