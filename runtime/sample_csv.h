#pragma once
// Writes every sample the engine appends as CSV: time,signal,value,unit,quality.
// Times are seconds with microsecond precision; values in shortest round-trip form.
// Thread contract: an EngineObserver, engine thread only.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "models/signal_registry.h"
#include "runtime/engine.h"

namespace fovea::runtime {

// "12.345678": t_ns in seconds, six decimals, exact (no floating point on the way).
void append_seconds(fmt::memory_buffer& out, std::int64_t t_ns);
// A CSV field, quoted (RFC 4180) only when it holds a comma, a quote or a line break.
void append_csv_field(fmt::memory_buffer& out, std::string_view field);

class SampleCsvWriter final : public EngineObserver {
  public:
    SampleCsvWriter(const models::SignalRegistry& registry, std::FILE* out);
    ~SampleCsvWriter() override;
    void on_samples(std::span<const models::Sample> samples) override;
    // Writes what is buffered; returns false after any write error.
    bool flush();
    std::uint64_t rows() const { return rows_; }

  private:
    const models::SignalRegistry& registry_;
    std::FILE* out_;
    fmt::memory_buffer buffer_;
    std::uint64_t rows_ = 0;
    bool failed_ = false;
};

}  // namespace fovea::runtime
