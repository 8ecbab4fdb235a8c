#pragma once
// The explore panel's render thread (issue #22 item 5: "it runs on a render thread; the
// GUI never stalls"). The GUI submits a job whenever the plot changes; a job submitted
// while another waits replaces it (only the newest picture matters), and the one being
// drawn finishes. Each finished picture goes to `done` on the render thread, with the
// generation it was submitted with, so the GUI can post it to itself and drop stale ones.
// Thread contract: submit() from one thread (the GUI); `done` runs on the render thread;
// the destructor waits for the picture being drawn.

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "instruments/explore/image.h"
#include "instruments/explore/item_table.h"
#include "instruments/explore/plot_renderer.h"

namespace fovea::instruments::explore {

struct RenderJob {
    std::shared_ptr<const ItemTable> table;
    std::shared_ptr<const std::vector<float>> doi;  // null: no brush
    PlotRequest request;                            // its table and doi are set from the above
    std::uint64_t generation = 0;
};

class RenderWorker {
  public:
    using Done = std::function<void(std::uint64_t generation, Quality quality, Image image)>;
    explicit RenderWorker(Done done);
    ~RenderWorker();
    RenderWorker(const RenderWorker&) = delete;
    RenderWorker& operator=(const RenderWorker&) = delete;

    void submit(RenderJob job);

  private:
    void run();

    Done done_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::optional<RenderJob> pending_;
    bool stop_ = false;
    PlotRenderer renderer_;  // the render thread's alone
    std::thread thread_;     // last: started when everything above exists
};

}  // namespace fovea::instruments::explore
