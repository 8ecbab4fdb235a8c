#pragma once
// `--samples FILE`: every sample the engine appends goes into a sample log
// (adapters/replay/sample_log_writer.h), which `fovea replay` can replay.
// With `keep` given, only the samples whose time it accepts (`fovea replay --from/--to`).
// Rows come in arrival order: samples that arrived late (store and forward) follow the
// live ones they arrived with, older than those. The file is a stream (a row once
// written stays). With ArrivalColumn::With (a session with Sparkplug buses) the late rows
// say so in their arrival field, and a replay delivers each where it arrived and as late
// (sample_log_source.h), so its engine and journal see what this session's saw.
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

    SampleLogObserver(const models::SignalRegistry& registry, std::FILE* out,
                      adapters::replay::ArrivalColumn arrival = {}, KeepTime keep = {})
        : writer_(registry, out, arrival), keep_(std::move(keep)) {}
    void on_late_samples(std::span<const models::Sample> samples) override { write(samples, true); }
    void on_samples(std::span<const models::Sample> samples) override { write(samples, false); }
    // Writes what is buffered; false after any write error.
    bool flush() { return writer_.flush(); }
    std::uint64_t rows() const { return writer_.rows(); }

  private:
    void write(std::span<const models::Sample> samples, bool late) {
        const auto put = [&](std::span<const models::Sample> part) {
            late ? writer_.write_late(part) : writer_.write(part);
        };
        if (!keep_) {
            put(samples);
            return;
        }
        std::size_t begin = 0;  // samples [begin, i) are kept and not yet written
        for (std::size_t i = 0; i < samples.size(); ++i)
            if (!keep_(samples[i].t_ns)) {
                put(samples.subspan(begin, i - begin));
                begin = i + 1;
            }
        put(samples.subspan(begin));
    }

    adapters::replay::SampleLogWriter writer_;
    KeepTime keep_;
};

}  // namespace fovea::runtime
