#pragma once
// Replays the sample logs Fovea itself writes (`--samples out.csv`, the format of
// adapters/replay/sample_log_format.h, written by SampleLogWriter) as a Source, so a recorded
// session replays into the same alarms. The files are read whole, merged in time order (rows of
// equal time keep their file order), and pushed with SampleSink::push() (it waits: nothing is
// dropped), paced at `speed` data seconds per wall second (or by a pacer the timeline controls), or
// as fast as the engine takes them. A row that arrived late in the recorded session (its arrival
// field says "late"; in a log without that field, a row older than its signal's previous row) is
// replayed as late (models/late_sample.h), and where it arrived: right after the row before it in
// its file, not at its own time, so the engine and the late-data journal see it among the live
// rows they saw it among then. Rows that are not samples, or name a signal the project does not
// have, are counted and reported with their file:line:col; reading continues. Thread contract:
// start()/stop() from the owning thread; status()/diagnostics() any.

#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "adapters/replay/pacer.h"
#include "adapters/source.h"
#include "models/diagnostic.h"
#include "models/sample.h"
#include "models/signal_registry.h"

namespace fovea::adapters::replay {

struct SampleLogConfig {
    std::string name = "samples";
    std::vector<std::filesystem::path> files;
    double speed = 0.0;                  // 0: as fast as the sink takes them
    std::shared_ptr<ReplayPacer> pacer;  // when set, it replaces `speed`
};

class SampleLogSource final : public Source {
  public:
    // Reads and checks every file now (the registry must be complete); problems are in
    // diagnostics() and counted in status().errors.
    SampleLogSource(SampleLogConfig config, const models::SignalRegistry& registry);
    ~SampleLogSource() override;

    std::string_view name() const override { return config_.name; }
    void start(models::SampleSink& sink) override;
    void stop() override;
    SourceStatus status() const override;
    bool finished() const override { return finished_.load(); }
    std::optional<std::int64_t> data_time_now() const override;
    models::Diagnostics diagnostics() const;

    static constexpr std::size_t kMaxDiagnostics = 100;

  private:
    // A sample and where it goes in the replay: its time, or for a late one the place of
    // the live row it arrived after.
    struct Placed {
        std::int64_t place_ns;
        models::Sample sample;
    };
    void read_file(const std::filesystem::path& file, const models::SignalRegistry& registry,
                   std::vector<Placed>& rows);
    void run(models::SampleSink& sink);

    SampleLogConfig config_;
    std::shared_ptr<ReplayPacer> pacer_;  // null: full speed
    std::vector<models::Sample> samples_;
    models::Diagnostics diagnostics_;  // written only while constructed
    SourceCounters status_;            // frames: the files' rows
    std::thread thread_;
    std::atomic<bool> stop_requested_{false};
    std::atomic<bool> finished_{false};
};

}  // namespace fovea::adapters::replay
