#pragma once
// Where a log's index (adapters/can/log_index.h) is kept, and its file: next to the log
// as LOG.fovea-index, or in $XDG_CACHE_HOME/fovea (~/.cache/fovea without it) when the
// log's folder cannot be written. An index is reused while the log's size and
// modification time are those it was built from; a stale, damaged or unreadable one is
// rebuilt and written again, never trusted.
//
// Usage:
//   auto kept = load_or_build_index("drive.log");   // what `fovea index LOG` runs
//   if (kept) open_log_at("drive.log", kept->index, t);
//
// The file is text, one record a line (what each means: log_index.h):
//   fovea-log-index 3               (older versions are rebuilt: 1 without TIME_NS, 2
//                                    without MDF4 cursors)
//   format candump
//   log SIZE MTIME_NS
//   frames COUNT FIRST_T_NS LAST_T_NS
//   entry T_NS OFFSET LINE INNER TIME_NS  (one per entry, in order; ResumePoint's fields)
//   cursor RESTART REACHED ...      (MDF4: after its entry, one per data group; ResumeCursor's
//                                    fields, then per channel group its four)
//   end ENTRIES CHECKSUM            (FNV-1a 64 of every byte before this line, hex)
// Thread contract: none; two processes indexing one log at once each write a whole file
// (written to a temporary name, then renamed), and either result is a valid index.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include "adapters/can/log_index.h"
#include "models/diagnostic.h"
#include "models/expected.h"

namespace fovea::adapters::can {

std::string format_log_index(const LogIndex& index);
// Errors name the line of `file` (the index) that is damaged.
models::Expected<LogIndex> parse_log_index(std::string_view text, const std::string& file);

// LOG.fovea-index, beside the log.
std::filesystem::path index_beside(const std::filesystem::path& log);
// The cache's file for `log`: its name and a hash of its absolute path (two logs of one
// name in different folders get different files).
std::filesystem::path index_in_cache(const std::filesystem::path& log);

struct KeptIndex {
    enum class Origin { Reused, Built, Rebuilt };
    LogIndex index;
    Origin origin = Origin::Built;
    std::filesystem::path file;  // where it is kept; empty when it could not be written
    std::string note;            // why it was rebuilt, or why it could not be kept
};

// The index of `log`: the kept one when it is valid and current, else built (reading
// the whole log; `progress` as for build_log_index()) and kept. Errors: the log cannot
// be read.
models::Expected<KeptIndex> load_or_build_index(
    const std::filesystem::path& log,
    const std::function<void(std::uint64_t bytes)>& progress = {});

}  // namespace fovea::adapters::can
