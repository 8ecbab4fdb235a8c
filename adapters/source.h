#pragma once
// What every adapter is to the runtime: something that, once started, pushes samples
// from its own thread into a sink until stopped.
// Thread contract: start() and stop() from the owning (runtime) thread; status() from
// any thread.

#include <cstdint>
#include <functional>
#include <optional>
#include <string_view>

#include "adapters/source_status.h"
#include "models/sample_sink.h"

namespace fovea::adapters {

class Source {
  public:
    virtual ~Source() = default;
    virtual std::string_view name() const = 0;
    // Starts the source's own thread; it pushes into `sink` until stop().
    virtual void start(models::SampleSink& sink) = 0;
    // Stops and joins. Once it returns the source no longer touches the sink.
    virtual void stop() = 0;
    // The shared counters (adapters/source_status.h); a source's own details are in its
    // own stats().
    virtual SourceStatus status() const = 0;
    // True once a finite source (a log, a scenario of fixed length) has delivered everything.
    virtual bool finished() const { return false; }
    // The data time this source would stamp on a sample taken now (live buses: wall
    // time; a paced simulator or replay: its scaled clock), so the display can measure
    // its latency; nullopt when data time does not follow the wall (full speed).
    virtual std::optional<std::int64_t> data_time_now() const { return std::nullopt; }

    // Owner, before start(): `callback` runs on the source's thread right after
    // finished() turned true, so the owner can wait for the end without polling
    // (Session::wait_finished). It must not block.
    void on_finished(std::function<void()> callback) { on_finished_ = std::move(callback); }

  protected:
    // Source thread: call once finished() returns true.
    void announce_finished() const {
        if (on_finished_) on_finished_();
    }

  private:
    std::function<void()> on_finished_;
};

}  // namespace fovea::adapters
