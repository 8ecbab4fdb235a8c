#pragma once
// Kept checkpoints (runtime/checkpoint_file.h) as the commands use them: `fovea index
// --project` plays the logs once and keeps their checkpoints; `fovea replay --from` and the
// replay window start from the latest one before their target, the logs resuming from
// their index (adapters/can/log_index.h).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adapters/can/log_index.h"
#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/app/replay_setup.h"
#include "runtime/checkpoint.h"
#include "runtime/checkpoint_file.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

// What `fovea index --project` reports about the file it kept.
struct KeptSummary {
    std::filesystem::path file;
    std::size_t count = 0;
    std::int64_t every_ns = 0;  // the spacing, after thinning out (Checkpointer)
};

// Plays `logs` once at full speed through `session` (opened from the logs, not started),
// takes the kept checkpoints and writes their file beside the first log (or in the cache).
// `progress(bytes)`: the logs' bytes read, every 100 ms. Errors: the replay cannot be set
// up, a log cannot be read, or the file cannot be written.
models::Expected<KeptSummary, models::Diagnostics> keep_replay_checkpoints(
    std::unique_ptr<runtime::Session> session, const ReplayLogs& logs,
    const std::function<void(std::uint64_t bytes)>& progress = {});

// The key of a replay of `logs` (their --bus mappings included) in `project`.
models::Expected<CheckpointKey, models::Diagnostic> replay_key(const Project& project,
                                                               const ReplayLogs& logs);

// Where a replay towards `target_ns` can start: the kept checkpoint and the logs' indexes.
struct KeptStart {
    std::int64_t start_ns = 0;  // the replay's first data time (its pacer's start)
    Checkpoint checkpoint;      // the latest one before the target
    adapters::can::LogResume resume;
    std::filesystem::path file;
};

struct KeptLookup {
    std::optional<KeptStart> start;  // none: play from the start of the logs
    std::string refused;             // "FILE: why" when a file was there but not usable
};

// The latest kept checkpoint of `logs` (CAN logs only) strictly before `start_ns + offset_ns`
// (a row at a checkpoint's own time may come before it was taken), `fresh` being the session
// of the project that will restore it (not started). None without a usable file, or when
// every checkpoint is at or after the target.
KeptLookup kept_start(runtime::Session& fresh, const ReplayLogs& logs, std::int64_t offset_ns);

}  // namespace fovea::runtime::app
