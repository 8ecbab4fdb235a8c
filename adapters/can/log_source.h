#pragma once
// Replays CAN logs as a Source: reads one or more candump or ASC logs, merges their
// frames in time order, decodes them with each bus's DBC databases and pushes the
// samples with SampleSink::push() (it waits when the engine is busy: nothing is lost),
// paced by a speed factor or as fast as the engine takes them.
//
// Usage (`fovea replay PROJECT --log LOG` builds this from the project's buses):
//   LogSourceConfig c;
//   c.logs = {"drive.log"};
//   LogBus bus;
//   bus.interface = "can0";                  // the bus name in the log ("*": any bus)
//   bus.databases = {std::move(db)};         // parsed DBCs
//   bus.options.j1939 = project_bus.j1939;
//   bus.ids = *register_bus_signals(Decoder(bus.databases, bus.options), "powertrain", registry);
//   c.buses.push_back(std::move(bus));
//   c.speed = 1.0;                           // 0: as fast as possible
//   LogSource source(std::move(c));
//   source.start(sink); ... source.finished() ... source.stop();
// Frames of buses no LogBus names, and frames no DBC knows, are counted (stats()).
// Sample times are the log's times (ns since the epoch for candump, since the start of
// measurement for ASC) plus `time_offset_ns`.
// Thread contract: start()/stop() from the owning thread; status(), stats() and
// diagnostics() from any thread.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "adapters/can/dbc.h"
#include "adapters/can/decoder.h"
#include "adapters/can/log_index.h"
#include "adapters/replay/pacer.h"
#include "adapters/source.h"

namespace fovea::adapters::can {

struct LogBus {
    std::string interface = "*";  // candump interface or ASC channel number; "*": every bus
    std::vector<Database> databases;
    DecoderOptions options;
    std::vector<models::SignalId>
        ids;  // per Decoder(databases, options) signal; kInvalidSignal: skip
};

struct LogSourceConfig {
    std::string name = "replay";
    std::vector<std::filesystem::path> logs;
    std::vector<LogBus> buses;
    double speed = 0.0;  // data seconds per wall second; 0: as fast as the sink takes it
    std::int64_t time_offset_ns = 0;
    // A pace the caller controls while the replay runs (the window's timeline: pause,
    // speed, seek ahead); when set, it replaces `speed`.
    std::shared_ptr<replay::ReplayPacer> pacer;
    // Continue where an engine checkpoint left the logs (runtime/checkpoint.h); see
    // LogResume.
    std::optional<LogResume> resume;
};

// What a replay counts beyond SourceStatus (where frames are the logs' frames, errors
// their malformed lines).
struct LogSourceStats {
    std::uint64_t unknown_frames = 0;   // no DBC of the bus has the ID
    std::uint64_t unmapped_frames = 0;  // on a bus no LogBus names
    // Read from the logs' files so far (a resumed log: from its index entry on), for a
    // progress line against their sizes.
    std::uint64_t bytes_read = 0;
};

class LogSource final : public Source {
  public:
    explicit LogSource(LogSourceConfig config);
    ~LogSource() override;

    std::string_view name() const override { return config_.name; }
    void start(models::SampleSink& sink) override;
    void stop() override;
    SourceStatus status() const override;
    bool finished() const override { return finished_.load(); }
    std::optional<std::int64_t> data_time_now() const override;
    LogSourceStats stats() const;
    // The located problems of the logs (malformed lines), once finished.
    models::Diagnostics diagnostics() const;

  private:
    void run(models::SampleSink& sink);

    LogSourceConfig config_;
    std::shared_ptr<replay::ReplayPacer> pacer_;  // null: full speed
    std::thread thread_;
    std::atomic<bool> stop_requested_{false};
    std::atomic<bool> finished_{false};
    SourceCounters status_;
    std::atomic<std::uint64_t> unknown_{0}, unmapped_{0}, bytes_read_{0};
    mutable std::mutex mutex_;  // guards diagnostics_
    models::Diagnostics diagnostics_;
};

}  // namespace fovea::adapters::can
