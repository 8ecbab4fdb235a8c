#pragma once
// Writes samples as a sample log (adapters/replay/sample_log_format.h), which
// SampleLogSource replays. Rows are buffered and written in blocks of about 1 MiB.
// With ArrivalColumn::With, rows have the arrival field: write_late()'s say "late".
// Thread contract: one thread at a time (in `fovea run --samples`, the engine thread).

#include <cstdint>
#include <cstdio>
#include <span>

#include <fmt/format.h>

#include "adapters/replay/sample_log_format.h"
#include "models/sample.h"
#include "models/signal_registry.h"

namespace fovea::adapters::replay {

class SampleLogWriter {
  public:
    // Writes the header now; `out` stays the caller's (it is flushed, never closed).
    SampleLogWriter(const models::SignalRegistry& registry, std::FILE* out,
                    ArrivalColumn arrival = ArrivalColumn::Without);
    ~SampleLogWriter();
    SampleLogWriter(const SampleLogWriter&) = delete;
    SampleLogWriter& operator=(const SampleLogWriter&) = delete;

    void write(std::span<const models::Sample> samples) { write(samples, false); }
    // Samples that arrived late (store and forward); as write() without the arrival field.
    void write_late(std::span<const models::Sample> samples) { write(samples, true); }
    // Writes what is buffered; false after any write error.
    bool flush();
    std::uint64_t rows() const { return rows_; }

  private:
    void write(std::span<const models::Sample> samples, bool late);

    const models::SignalRegistry& registry_;
    std::FILE* out_;
    ArrivalColumn arrival_;
    fmt::memory_buffer buffer_;
    std::uint64_t rows_ = 0;
    bool failed_ = false;
};

}  // namespace fovea::adapters::replay
