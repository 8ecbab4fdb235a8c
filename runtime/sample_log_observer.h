#pragma once
// `--samples FILE`: every sample the engine appends goes into a sample log
// (adapters/replay/sample_log_writer.h), which `fovea replay` can replay.
// Thread contract: an EngineObserver, engine thread only.

#include <cstdint>
#include <cstdio>
#include <span>

#include "adapters/replay/sample_log_writer.h"
#include "models/signal_registry.h"
#include "runtime/engine.h"

namespace fovea::runtime {

class SampleLogObserver final : public EngineObserver {
  public:
    SampleLogObserver(const models::SignalRegistry& registry, std::FILE* out)
        : writer_(registry, out) {}
    void on_samples(std::span<const models::Sample> samples) override { writer_.write(samples); }
    // Writes what is buffered; false after any write error.
    bool flush() { return writer_.flush(); }
    std::uint64_t rows() const { return writer_.rows(); }

  private:
    adapters::replay::SampleLogWriter writer_;
};

}  // namespace fovea::runtime
