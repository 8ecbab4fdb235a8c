#pragma once
// `--samples FILE`: every sample the engine appends goes into a sample log
// (adapters/replay/sample_log_writer.h), which `fovea replay` can replay.
// With `keep` given, only the samples whose time it accepts (`fovea replay --from/--to`).
// Rows come in arrival order: samples that arrived late (store and forward) follow the
// live ones they arrived with, older than those. The file is a stream (a row once
// written stays), and the order tells a replay which rows came late: a row older than
// its signal's previous row is inserted into the past there too (sample_log_source.h).
// Thread contract: an EngineObserver, engine thread only.

#include <cstdint>
#include <cstdio>
#include <functional>
#include <span>
#include <utility>

#include "adapters/replay/sample_log_writer.h"
#include "models/signal_registry.h"
#include "runtime/engine.h"

namespace fovea::runtime {

class SampleLogObserver final : public EngineObserver {
  public:
    using KeepTime = std::function<bool(std::int64_t t_ns)>;

    SampleLogObserver(const models::SignalRegistry& registry, std::FILE* out, KeepTime keep = {})
        : writer_(registry, out), keep_(std::move(keep)) {}
    void on_late_samples(std::span<const models::Sample> samples) override { on_samples(samples); }
    void on_samples(std::span<const models::Sample> samples) override {
        if (!keep_) {
            writer_.write(samples);
            return;
        }
        std::size_t begin = 0;  // samples [begin, i) are kept and not yet written
        for (std::size_t i = 0; i < samples.size(); ++i)
            if (!keep_(samples[i].t_ns)) {
                writer_.write(samples.subspan(begin, i - begin));
                begin = i + 1;
            }
        writer_.write(samples.subspan(begin));
    }
    // Writes what is buffered; false after any write error.
    bool flush() { return writer_.flush(); }
    std::uint64_t rows() const { return writer_.rows(); }

  private:
    adapters::replay::SampleLogWriter writer_;
    KeepTime keep_;
};

}  // namespace fovea::runtime
