#pragma once
// Checkpoint files (issue #21 items 2-3): a replay's checkpoints (runtime/checkpoint.h) kept
// between runs, so `fovea replay --from` and a new replay window start near their target
// instead of at the start of a day-long log. Beside the first log as LOG.fovea-checkpoints,
// or in $XDG_CACHE_HOME/fovea when its folder cannot be written (as its index,
// adapters/can/log_index_file.h); one file per log, holding the checkpoints of the project
// that wrote it last.
//
// A file is only used for the replay it was made by: its key is the logs' identities (size
// and modification time, in the replay's order) and a hash of everything that changes the
// engine's output: the project as written (runtime/project_writer.h, so every limit and
// setting), the bytes of its DBCs and its shelving file, and the --bus mappings. A key that
// does not match, a damaged file (CRC-64 over the payload) or one of another format version
// is refused with a sentence saying why: never a wrong state.
//
// The file is a line "fovea-checkpoints VERSION CRC64" (hex) and a Boost.Serialization binary
// archive: the key, the replay's start (the pacer's first data time), and the checkpoints.
// A kept checkpoint holds each signal's newest sample only (Checkpoint::history_ns 0): the
// rules read their own state, and a window restoring it plays the history window before its
// target again (runtime/checkpoint.h). Binary archives are for the machine that wrote them;
// another's is refused by Boost's own header check.
// Thread contract: none (plain functions); the session given to read_checkpoints() is only read.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "adapters/can/log_index.h"
#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/checkpoint.h"
#include "runtime/project.h"
#include "runtime/session.h"

namespace fovea::runtime {

inline constexpr std::uint32_t kCheckpointFileVersion = 1;

struct CheckpointKey {
    std::uint64_t project = 0;  // the project, its DBCs, shelving file and bus mappings
    std::vector<adapters::can::LogIdentity> logs;  // in the replay's order
    bool operator==(const CheckpointKey&) const = default;
};

// Errors: a log or a file the project names cannot be read (file: reason).
models::Expected<CheckpointKey, models::Diagnostic> checkpoint_key(
    const Project& project, const std::vector<std::filesystem::path>& logs,
    const std::vector<std::string>& bus_mappings);

struct KeptCheckpoints {
    std::int64_t start_ns = 0;  // the data time of the replay's first sample (its pacer's start)
    std::vector<Checkpoint> checkpoints;  // by time
};

// How a replay that keeps its checkpoints takes them: every 10 s of data time, each signal's
// newest sample only, up to 1024 (a day-long log then has one every 2 min 48 s or closer).
Checkpointer::Options kept_checkpoint_options();

std::string format_checkpoints(const CheckpointKey& key, const KeptCheckpoints& kept);
// `fresh`: a session of the same project that has processed nothing; the DOI engine's and the
// KPI tracker's settings come from it. Errors: why the bytes cannot be used, a sentence.
models::Expected<KeptCheckpoints, std::string> parse_checkpoints(std::string_view bytes,
                                                                 const CheckpointKey& key,
                                                                 Session& fresh);

std::filesystem::path checkpoints_beside(const std::filesystem::path& log);
std::filesystem::path checkpoints_in_cache(const std::filesystem::path& log);

// Writes the file for `first_log` atomically, beside it or else in the cache. Returns where
// it went; errors say why neither could be written.
models::Expected<std::filesystem::path, models::Diagnostic> keep_checkpoints(
    const std::filesystem::path& first_log, const CheckpointKey& key, const KeptCheckpoints& kept);

struct ReadCheckpoints {
    std::optional<KeptCheckpoints> kept;  // none: no usable file
    std::filesystem::path file;           // the file read (used or refused)
    std::string refused;                  // "FILE: why" when a file was there but not usable
};
// The kept checkpoints of `first_log` for `key`: the file beside it, else the cache's.
ReadCheckpoints read_checkpoints(const std::filesystem::path& first_log, const CheckpointKey& key,
                                 Session& fresh);

}  // namespace fovea::runtime
