#pragma once
// Where adapters put what they decode. The engine implements it; adapters see only
// this interface, so they never include the engine. A paced replay source also pushes
// data-time marks (signal kDataTimeMark, models/sample.h), which are not samples.
// Thread contract: any thread, concurrently (several adapters push at once).

#include <cstddef>
#include <span>

#include "models/sample.h"

namespace fovea::models {

class SampleSink {
  public:
    virtual ~SampleSink() = default;

    // Live sources: never blocks. Returns how many samples were accepted, from the
    // front of the batch; the rest are counted as dropped by the sink.
    virtual std::size_t offer(std::span<const Sample> batch) = 0;

    // Sources that can wait without losing data (logs, a simulator at full speed):
    // blocks until the whole batch is accepted. Returns false when the sink was closed,
    // in which case the unaccepted rest is counted as dropped.
    virtual bool push(std::span<const Sample> batch) = 0;
};

}  // namespace fovea::models
