#pragma once
// What every replay shares (`fovea replay`, `fovea render --log`, the window's replay
// timeline): the logs sorted by kind, and a session whose only source is those logs,
// decoded as the project's buses would decode them live.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adapters/can/log_index.h"
#include "adapters/replay/pacer.h"
#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/project.h"
#include "runtime/report/html_report.h"
#include "runtime/session.h"

namespace fovea::adapters::can {
class LogSource;
}
namespace fovea::adapters::replay {
class SampleLogSource;
}

namespace fovea::runtime::app {

// `--bus LOGBUS=PROJECTBUS`: the frames of the CAN logs' bus LOGBUS (a candump interface,
// an ASC, TRC, BLF or MDF4 channel number) are the project's bus PROJECTBUS, instead of
// those of its own interface (a SocketCAN bus) or of every bus (a simulated one).
struct BusMapping {
    std::string log_bus;
    std::string project_bus;
};

struct ReplayLogs {
    std::vector<std::filesystem::path> can_logs;     // candump, ASC, TRC, BLF, MDF4
    std::vector<std::filesystem::path> sample_logs;  // .csv from `fovea run --samples`
    std::vector<BusMapping> bus_map;                 // for the CAN logs
    // Continue after an engine checkpoint (runtime/checkpoint.h), which the caller restores
    // into the session before it starts; CAN logs only (a sample log has no index).
    std::optional<adapters::can::LogResume> resume;
};

// Sorts logs by kind and reads the `--bus` mappings; an error when both kinds are given
// (their times would not agree), or a mapping is not LOGBUS=PROJECTBUS.
models::Expected<ReplayLogs, models::Diagnostic> sort_logs(
    const std::vector<std::filesystem::path>& logs, const std::vector<std::string>& buses = {});

struct Replay {
    std::unique_ptr<runtime::Session> session;  // not started
    // Exactly one of these is the session's source.
    const adapters::replay::SampleLogSource* samples = nullptr;
    const adapters::can::LogSource* can = nullptr;
    models::Diagnostics warnings;  // the logs' malformed lines, the DBCs' warnings
};

// A session of `project` replaying `logs`, paced by `pacer` (null: as fast as the
// engine takes the samples). Errors: the project's signals or DBCs cannot be set up.
models::Expected<Replay, models::Diagnostics> make_replay(
    const runtime::Project& project, const ReplayLogs& logs,
    std::shared_ptr<adapters::replay::ReplayPacer> pacer);
// The same on a session already opened with SessionOptions::sources_from_logs
// (Session::open), which becomes the replay's.
models::Expected<Replay, models::Diagnostics> make_replay(
    std::unique_ptr<runtime::Session> session_from_logs, const ReplayLogs& logs,
    std::shared_ptr<adapters::replay::ReplayPacer> pacer);

// After the replay: what the source read, for the report (html_report.h).
report::SourceCounts replay_counts(const Replay& replay, const ReplayLogs& logs);

// After the replay: the source's counts as one line ("replayed ..."), and whether it
// read every line cleanly.
std::string replay_summary(const Replay& replay, bool& clean);

}  // namespace fovea::runtime::app
