#include "instruments/explore/panel/render_worker.h"

#include <utility>

namespace fovea::instruments::explore {

RenderWorker::RenderWorker(Done done) : done_(std::move(done)), thread_([this] { run(); }) {}

RenderWorker::~RenderWorker() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
}

void RenderWorker::submit(RenderJob job) {
    {
        std::lock_guard lock(mutex_);
        pending_ = std::move(job);
    }
    wake_.notify_one();
}

void RenderWorker::run() {
    for (;;) {
        RenderJob job;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stop_ || pending_.has_value(); });
            if (stop_) return;
            job = std::move(*pending_);
            pending_.reset();
        }
        job.request.table = job.table.get();
        job.request.doi = job.doi ? std::span<const float>(*job.doi) : std::span<const float>();
        Image image;
        renderer_.render(job.request, image);
        done_(job.generation, job.request.quality, std::move(image));
    }
}

}  // namespace fovea::instruments::explore
