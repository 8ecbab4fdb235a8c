#pragma once
// candump logs (can-utils): reading and writing.
//
// Read forms, one frame per line (lib.c's parse_canframe() is the reference for the
// compact form):
//   (1543509533.000838) can0 123#DEADBEEF          candump -l / -L
//   (1543509533.000838) can0 1F334455#R4           remote frame (optional DLC)
//   (1543509533.000838) can0 123##1112233          CAN FD: '##', flags nibble (1 BRS, 2 ESI)
//   (1543509533.000838) can0 20000080#0000...      error frame (CAN_ERR_FLAG in the ID)
//    (1543509533.000838)  can0  123   [4]  01 02 03 04   candump -t a (default form;
//   "[04]" two digits = FD), "remote request" for remote frames; -t d/z relative
//   times, -t A "(2018-11-29 16:38:53.000838)" read as UTC; no timestamp = time 0.
// Blank lines and lines starting with '#' are skipped.
//
// Written form: `(sec.usec) iface ID#DATA` with "##<flags>" for FD and "#R<dlc>" for
// remote frames, which canplayer, log2asc and candump's own readers accept.
// Thread contract: a reader or writer is used by one thread at a time.

#include <cstdio>
#include <memory>
#include <string>
#include <string_view>

#include "adapters/can/detail/line_reader.h"
#include "adapters/can/detail/text.h"
#include "adapters/can/log_reader.h"

namespace fovea::adapters::can {

class CandumpReader final : public LogReader {
  public:
    CandumpReader(std::unique_ptr<detail::LineReader> lines, std::string file);
    std::size_t read(std::span<CanFrame> out, std::span<std::uint64_t> lines = {}) override;
    std::error_code io_error() const override { return lines_->io_error(); }
    std::optional<ResumePoint> resume_point() const override;
    models::Expected<void> resume_at(ResumePoint point) override;

  private:
    Parsed parse_line(std::string_view line, CanFrame& f);
    Parsed parse_compact(std::string_view token, CanFrame& f);
    Parsed parse_default_form(detail::Cursor& c, std::string_view id, CanFrame& f);

    std::unique_ptr<detail::LineReader> lines_;
    const char* lines_begin_ = nullptr;  // the line being parsed, for columns
};

// The longest line format_candump_line() writes (for an interface name of at most
// kMaxInterfaceName characters; longer names are cut).
inline constexpr std::size_t kMaxInterfaceName = 64;
inline constexpr std::size_t kMaxCandumpLine = 256;

// Writes `f` as one candump -l line ending in '\n' into `out` (at least
// kMaxCandumpLine bytes) and returns its length. Time is written in microseconds,
// as candump does (sub-microsecond digits are truncated).
std::size_t format_candump_line(const CanFrame& f, std::string_view interface, char* out);
void append_candump_line(std::string& out, const CanFrame& f, std::string_view interface);

// Appends frames to a FILE* (owned by the caller) in candump -l form.
class CandumpWriter {
  public:
    explicit CandumpWriter(std::FILE* file) : file_(file) {}
    // False when the write failed (errno says why); the frame is then counted as failed.
    bool write(const CanFrame& f, std::string_view interface);
    // Writes a comment line ("# text"); readers skip it (canplayer too).
    bool comment(std::string_view text);
    bool flush();
    std::uint64_t frames_written() const { return written_; }
    std::uint64_t frames_failed() const { return failed_; }

  private:
    std::FILE* file_;
    std::uint64_t written_ = 0;
    std::uint64_t failed_ = 0;
};

}  // namespace fovea::adapters::can
