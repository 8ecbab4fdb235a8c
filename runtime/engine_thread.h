#pragma once
// Runs Engine::step() on a thread of its own, with `now` from a Clock.
// Thread contract: start() and stop() from the thread that owns the engine.

#include <atomic>
#include <chrono>
#include <thread>

#include "runtime/clock.h"
#include "runtime/engine.h"

namespace fovea::runtime {

class EngineThread {
  public:
    EngineThread(Engine& engine, const Clock& clock,
                 std::chrono::milliseconds tick = std::chrono::milliseconds{10});
    ~EngineThread();
    EngineThread(const EngineThread&) = delete;
    EngineThread& operator=(const EngineThread&) = delete;

    void start();
    // Stop the sources first. Then stop() closes the queue (anything offered later is
    // counted as dropped), processes every sample accepted before, and joins.
    void stop();
    bool running() const { return thread_.joinable(); }

  private:
    void run();

    Engine& engine_;
    const Clock& clock_;
    const std::chrono::milliseconds tick_;
    std::atomic<bool> stop_requested_{false};
    std::thread thread_;
};

}  // namespace fovea::runtime
