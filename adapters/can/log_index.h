#pragma once
// The index of a CAN log: where reading can resume (a byte offset and line count) every
// kFramesPerEntry frames, with the time of the first frame read from there, so that a
// seek to a time reads at most kFramesPerEntry frames before it instead of the whole log.
//
// Usage:
//   auto index = build_log_index("drive.log");        // one pass of the log's reader
//   auto reader = open_log_at("drive.log", *index, t);  // positioned at or before t
//   // then read() and drop the frames before t
//
// Which formats get entries: those whose reader can resume at a byte offset
// (LogReader::resume_point()): candump, TRC and ASC by line (relative-time ASC with the
// time its next line counts from); BLF by log container and object; MDF4 by each data
// group's record stream position and reorder state (mdf4.h: a seek reads at most one
// reorder window of records again; no entry where a frame more than that window out of
// order waits in the merge).
// The index is exact for a log whose frames are in time order (what loggers write); in
// a log with frames out of order, an entry is added only where the time has not gone
// back, so that a seek never starts after a frame at or after its target.
// Thread contract: none (plain values and functions).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "adapters/can/log_format.h"
#include "adapters/can/log_reader.h"
#include "models/diagnostic.h"
#include "models/expected.h"

namespace fovea::adapters::can {

struct LogIndexEntry {
    std::int64_t t_ns = 0;  // the time of the first frame read from `at`
    ResumePoint at;
    bool operator==(const LogIndexEntry&) const = default;
};

// What the index was built from: a log is unchanged while both stay the same.
struct LogIdentity {
    std::uint64_t size = 0;
    std::int64_t mtime_ns = 0;
    bool operator==(const LogIdentity&) const = default;
};

struct LogIndex {
    LogFormat format = LogFormat::Candump;
    LogIdentity log;
    std::uint64_t frames = 0;
    std::int64_t first_t_ns = 0, last_t_ns = 0;  // the earliest and latest frame times
    // In file order, offsets increasing, times non-decreasing; the first is the start of
    // the file (offset 0) whenever the log has a frame.
    std::vector<LogIndexEntry> entries;
    bool operator==(const LogIndex&) const = default;

    // The entry to read from so that every frame at or after `t_ns` comes after it: the
    // last one whose time is before `t_ns` (the start when none is).
    LogIndexEntry entry_before(std::int64_t t_ns) const;
};

inline constexpr std::uint64_t kFramesPerEntry = 4096;

// Where a replay continues after an engine checkpoint at `t_ns` (sample time: the log's time
// plus the replay's time offset; runtime/checkpoint.h): each log from its index entry before
// that time, its frames before the first one at or after it dropped. A replay merging the
// logs had consumed exactly those frames when its engine reached t_ns: the merge takes the
// earliest head, so no log's head at or after t_ns goes while another's is before it.
struct LogResume {
    std::int64_t t_ns = 0;
    std::vector<LogIndex> indexes;  // one per log, in the replay's order
};

// The size and modification time of `log`; an error when it cannot be read.
models::Expected<LogIdentity> identify_log(const std::filesystem::path& log);

// Reads the whole log once; `progress(bytes_read)` is called every few MB when given.
// Errors: the log cannot be opened, or reading it failed part way.
models::Expected<LogIndex> build_log_index(
    const std::filesystem::path& log,
    const std::function<void(std::uint64_t bytes)>& progress = {});

// A reader of `log` positioned at index.entry_before(t_ns); the caller drops the frames
// before t_ns. Errors: the log cannot be opened or its reader cannot resume there.
models::Expected<std::unique_ptr<LogReader>> open_log_at(const std::filesystem::path& log,
                                                         const LogIndex& index, std::int64_t t_ns);

}  // namespace fovea::adapters::can
