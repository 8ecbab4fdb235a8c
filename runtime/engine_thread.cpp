#include "runtime/engine_thread.h"

namespace fovea::runtime {

EngineThread::EngineThread(Engine& engine, const Clock& clock, std::chrono::milliseconds tick)
    : engine_(engine), clock_(clock), tick_(tick) {}

EngineThread::~EngineThread() {
    stop();
}

void EngineThread::start() {
    if (thread_.joinable()) return;
    stop_requested_.store(false);
    thread_ = std::thread([this] { run(); });
}

void EngineThread::stop() {
    if (!thread_.joinable()) return;
    stop_requested_.store(true);
    engine_.queue().close();
    thread_.join();
}

void EngineThread::run() {
    while (!stop_requested_.load(std::memory_order_relaxed)) engine_.step(clock_.now_ns(), tick_);
    // The queue is closed: nothing new can arrive, so one more step takes the rest.
    engine_.step(clock_.now_ns());
}

}  // namespace fovea::runtime
