#pragma once
// Appends every frame a live bus delivers to candump -l logs (the form canplayer replays
// and every reader of ours reads), with what else happened on the bus written inline as
// comment lines, which canplayer skips (it replays only lines that start with '('):
//
//   # fovea recording of bus 'body' on vcan0, file 1, started 2024-05-01T10:00:00.000000Z
//   (1714557600.000125) vcan0 123#DEADBEEF
//   # (1714557600.512000) vcan0 dropped 12 frames (kernel receive queue full; 12 in total)
//   # (1714557601.000000) vcan0 bus-state error-passive tx-errors 128 rx-errors 0
//   # (1714557602.250000) vcan0 link down (Network is down)
//
// Durability: lines are collected in memory and written with write(2) as whole lines.
// poll(now) writes them once the oldest is half of `flush_ns` old, so with poll() called
// every poll_interval() no line waits longer than flush_ns: after a kill -9 the file
// holds every frame older than that, and reads cleanly up to its last complete line
// (each file is opened O_APPEND and only ever grows). `sync` adds fdatasync(2) to each
// flush for power loss, at the cost of latency. Rotation starts a new file (never
// appending to an old one) by size or by data time; files are named
// <bus>-<UTC start time>.log, "-2", "-3" ... when the name is taken.
// A full disk (ENOSPC, EDQUOT) or file size limit (EFBIG) stops the recording for good:
// what the failed flush wrote is cut off again (ftruncate), so every file ends with a
// whole line; its lines and all later ones count as lost; `stats().stopped` says so. Other write
// errors start a new file a flush period later. Thread contract: one thread (the bus's I/O thread);
// stats() from the same thread.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "adapters/can/frame.h"
#include "models/location.h"

namespace fovea::adapters::can {

struct RecorderConfig {
    std::filesystem::path dir;              // created if missing
    std::string bus = "can";                // file name prefix
    std::string interface = "can0";         // written on every line: what canplayer maps
    std::int64_t flush_ns = 1'000'000'000;  // at most this much data at risk
    std::size_t flush_bytes = 256 * 1024;   // write out earlier when this much is buffered
    std::uint64_t rotate_bytes = 0;         // start a new file beyond this size (0: never)
    std::int64_t rotate_ns = 0;             // ... or after this much data time (0: never)
    bool sync = false;                      // fdatasync after every flush

    bool operator==(const RecorderConfig&) const = default;
};

// [record]: recording of live CAN buses as candump logs. On when `dir` is set or
// `fovea run --record DIR` asks (the command line wins). `recorder` is the file policy
// (flush, rotation, sync); its dir, bus and interface are filled in per bus.
struct RecordSettings {
    models::Location where;
    std::optional<std::filesystem::path> dir;
    RecorderConfig recorder;

    bool operator==(const RecordSettings&) const = default;
};

struct RecorderStats {
    std::uint64_t frames = 0;  // frame lines written to a file
    std::uint64_t notes = 0;   // comment lines written
    std::uint64_t bytes = 0;   // bytes written, all files
    std::uint64_t flushes = 0;
    std::uint64_t files = 0;       // files opened
    std::uint64_t lost_lines = 0;  // lines a failed write or open could not keep
    std::uint64_t write_errors = 0;
    std::string last_error;  // empty when none
    bool stopped = false;    // out of space: nothing more is written (see above)
};

class Recorder {
  public:
    explicit Recorder(RecorderConfig config);
    ~Recorder();  // close()
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    // One received frame, at its capture time.
    void frame(const CanFrame& f);
    // A comment line "# (time) interface text" (no line breaks inside `text`).
    void note(std::int64_t t_ns, std::string_view text);
    // Writes out what is buffered when it is due (see above). `now_ns` is wall time,
    // on the same scale as frame times.
    void poll(std::int64_t now_ns);
    // How often poll() must run for the flush_ns promise to hold.
    std::int64_t poll_interval_ns() const { return config_.flush_ns / 4; }
    // Writes out everything buffered now. False when a write failed.
    bool flush();
    // Flushes, writes a closing comment and closes the file; a later line opens a new one.
    void close(std::int64_t now_ns);

    const RecorderStats& stats() const { return stats_; }
    // Every file this recorder opened, oldest first.
    const std::vector<std::filesystem::path>& files() const { return files_; }
    const RecorderConfig& config() const { return config_; }

  private:
    void before_line(std::int64_t t_ns, std::size_t line_bytes);
    bool open_file(std::int64_t t_ns);
    void close_file(std::int64_t t_ns, bool write_trailer);
    void fail(const std::string& what, const std::filesystem::path& path, int err);

    const RecorderConfig config_;
    RecorderStats stats_;
    std::vector<std::filesystem::path> files_;
    std::string buffer_;  // complete lines not yet written
    std::uint64_t buffered_lines_ = 0;
    std::uint64_t buffered_frames_ = 0;
    std::uint64_t buffered_notes_ = 0;
    std::int64_t oldest_buffered_ns_ = 0;
    int fd_ = -1;
    std::uint64_t file_bytes_ = 0;  // written to the current file
    std::int64_t file_start_ns_ = 0;
    std::uint64_t file_frames_ = 0;
    std::int64_t last_t_ns_ = 0;  // newest line's time, for the closing comment
    bool open_failed_ = false;
    std::int64_t open_failed_at_ns_ = 0;
};

}  // namespace fovea::adapters::can
