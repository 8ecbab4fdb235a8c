#include "runtime/app/board/blur_worker.h"

#include <QElapsedTimer>

namespace fovea::runtime::app::board {

BlurWorker::BlurWorker(const models::display::SdofSettings& settings,
                       const instruments::sdof::Calibration& calibration)
    : blur_(settings, calibration), thread_([this] { run(); }) {}

BlurWorker::~BlurWorker() {
    {
        std::lock_guard lock(mutex_);
        quit_ = true;
        waiting_.reset();
    }
    wake_.notify_one();
    thread_.join();
}

void BlurWorker::submit(Job job) {
    {
        std::lock_guard lock(mutex_);
        if (waiting_ && waiting_->settings && !job.settings)  // keep a change it replaces
            job.settings = std::move(waiting_->settings);
        if (waiting_ && waiting_->calibration && !job.calibration)
            job.calibration = waiting_->calibration;
        waiting_ = std::move(job);
    }
    wake_.notify_one();
}

bool BlurWorker::waiting() const {
    std::lock_guard lock(mutex_);
    return waiting_.has_value();
}

void BlurWorker::set_before_composite(std::function<void()> hook) {
    std::lock_guard lock(mutex_);
    before_composite_ = std::move(hook);
}

void BlurWorker::run() {
    for (;;) {
        Job job;
        std::function<void()> hook;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [this] { return quit_ || waiting_.has_value(); });
            if (quit_) return;
            job = std::move(*waiting_);
            waiting_.reset();
            hook = before_composite_;
        }
        if (hook) hook();
        QElapsedTimer timer;
        timer.start();
        if (job.settings) blur_.set_settings(*job.settings);
        if (job.calibration) blur_.set_calibration(*job.calibration);
        if (job.activity_ns >= 0) blur_.note_activity(job.activity_ns);
        finish_blurred_frame(job.frame, blur_, job.display_now_ns);
        composited_.fetch_add(1, std::memory_order_relaxed);
        const double ms = static_cast<double>(timer.nsecsElapsed()) * 1e-6;
        {
            std::lock_guard lock(mutex_);
            if (quit_) return;  // the receiver is going away
        }
        Q_EMIT frame_ready(std::move(job.frame.board), job.epoch, ms);
    }
}

}  // namespace fovea::runtime::app::board
