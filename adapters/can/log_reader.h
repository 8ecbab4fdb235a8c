#pragma once
// Streaming readers of CAN logs (candump, Vector ASC, PEAK TRC, Vector BLF, ASAM MDF4):
// frames come out in file order (MDF4: in time order across its data groups), a batch
// at a time, and every record that is not a frame is either skipped on purpose
// (comments, headers, status and statistics events, objects and records of other
// buses: counted as `skipped`) or reported as malformed with its location (counted,
// located, and reading continues where the format allows it).
//
// Usage:
//   auto reader = open_log("drive.blf");          // the format found from the content
//   if (!reader) { print(reader.error().str()); }
//   std::array<CanFrame, 256> batch;
//   while (std::size_t n = (*reader)->read(batch)) { ... }
//   (*reader)->diagnostics();  (*reader)->stats();
//
// Frames carry `bus` = index into bus_names() (the candump interface; the ASC, TRC,
// BLF or MDF4 channel number as the file spells it, "1", "2", ...; in order of first
// appearance). Times: candump, BLF and MDF4 give the capture time (ns since the epoch:
// BLF and MDF4 from the start time in their header, read as UTC; candump relative
// timestamps since the start); ASC and TRC give the time since the start of measurement.
// Locations: text formats by line and column, binary formats (BLF, MDF4) by byte offset
// in the file (for an object inside a compressed BLF container, the container's offset).
// Thread contract: a reader is used by one thread at a time.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "adapters/can/frame.h"
#include "adapters/can/log_format.h"
#include "models/diagnostic.h"
#include "models/expected.h"

namespace fovea::adapters::can {

namespace detail {
class LineReader;
}

struct LogStats {
    std::uint64_t records = 0;    // lines of a text log, objects of a BLF, records of an MDF4
    std::uint64_t frames = 0;     // frames delivered
    std::uint64_t skipped = 0;    // blank, comment, header, status and statistics lines;
                                  // BLF objects and MDF4 records that are not CAN frames
    std::uint64_t malformed = 0;  // records that are not frames although they should be
    std::uint64_t bytes = 0;      // bytes read from the file
};

// Where one MDF4 data group's reading continues (Mdf4Reader; adapters/can/mdf4.h says how it
// is used). Positions count bytes in the data group's record stream (its DT/DZ blocks joined).
struct ResumeCursor {
    // The earliest record whose frame was read but not delivered (the reorder queue's and
    // the merge's read-ahead); `reached` where reading had got to. The records between the
    // two are read again without counting them, so that the frames not delivered yet come
    // out again and the delivered ones do not.
    std::uint64_t restart = 0;
    std::uint64_t reached = 0;
    // Unsorted groups: the latest frame time read, and the latest delivered frame (time,
    // record position): frames between restart and reached up to it were delivered.
    std::int64_t newest_ns = 0;
    std::int64_t delivered_ns = 0;
    std::uint64_t delivered_at = 0;
    bool done = false;  // the group's records ended (or reading them stopped) at `reached`
    // Per channel group: records read before `reached`; the VLSD source's stream position
    // and entry offset to fetch from (2 numbers each); unreadable records reported (0/1).
    std::vector<std::uint64_t> records_of;
    std::vector<std::uint64_t> variable;
    std::vector<std::uint8_t> reported;
    bool operator==(const ResumeCursor&) const = default;
};

// Where a reader can continue reading a file it has read before (adapters/can/log_index.h
// keeps these). Text formats: the byte offset of the next unread line and the number of
// lines before it (so that messages after a resume name the right line). BLF: the byte
// offset of a log container and the byte in its inflated objects where the next object
// starts. ASC with relative timestamps: also the time the next line's timestamp counts
// from (the time of the timestamped line before it, ns; 0 after a Begin or End line).
// MDF4: offset 0, `line` the frames delivered before it, and one ResumeCursor per data
// group (the others leave `cursors` empty).
struct ResumePoint {
    std::uint64_t offset = 0;
    std::uint64_t line = 0;
    std::uint64_t inner = 0;
    std::int64_t time_ns = 0;
    std::vector<ResumeCursor> cursors;
    bool operator==(const ResumePoint&) const = default;
};

class LogReader {
  public:
    virtual ~LogReader() = default;

    // Fills `out` from the front with the next frames; returns how many (0: the end).
    // When `positions` is not empty (it must then be as long as `out`), positions[i] is
    // where out[i] was read: its 1-based line (text formats) or its byte offset (BLF:
    // of the object, or of the container holding it; MDF4: of the record).
    virtual std::size_t read(std::span<CanFrame> out, std::span<std::uint64_t> positions = {}) = 0;

    LogFormat format() const { return format_; }
    // When the frames' times count from, ns since the epoch: the start of measurement in
    // the header of a BLF or MDF4, 0 for ASC and TRC (their times count from it);
    // nullopt for candump, whose lines carry the capture time.
    virtual std::optional<std::int64_t> measurement_start_ns() const { return std::nullopt; }
    // Where reading continues now, when this reader can later resume there (resume_at()):
    // candump, TRC and ASC, between lines (relative-time ASC with the time its next line
    // counts from); BLF between objects (not inside the part of an object that began in
    // the container before); MDF4 between frames, per data group (ResumeCursor), except
    // where its reorder window cannot be restored exactly (mdf4.h). nullopt inside an
    // over-long line.
    virtual std::optional<ResumePoint> resume_point() const { return std::nullopt; }
    // On a reader that has read nothing yet: continues at `point`, which resume_point()
    // gave while reading the same file. The header (the lines up to the first frame) is
    // read first, so that its settings (ASC number base, TRC version and columns) are
    // what they are when the file is read straight through; stats() and diagnostics()
    // count from `point` on. Bus indices may differ from a straight read's (bus_names()
    // names them). Errors: a format that cannot resume, a file that cannot seek
    // (standard input).
    virtual models::Expected<void> resume_at(ResumePoint point);
    const LogStats& stats() const { return stats_; }
    // The located problems: the first kMaxDiagnostics of them (stats().malformed counts all).
    const models::Diagnostics& diagnostics() const { return diagnostics_; }
    const std::vector<std::string>& bus_names() const { return buses_; }
    // Set when reading the file failed part way (the frames before were read).
    virtual std::error_code io_error() const = 0;

    static constexpr std::size_t kMaxDiagnostics = 1000;
    static constexpr std::size_t kMaxBuses = 256;

  protected:
    LogReader(std::string file, LogFormat format) : file_(std::move(file)), format_(format) {}

    // What a format's line parser makes of a line; a Malformed one leaves its column
    // and message in error_column_ and error_message_.
    enum class Parsed { Frame, Skip, Malformed };
    // The read() of every line-based format: lines of `lines` through `parse_line`
    // into `out`, counted, skipped or reported (detail/read_lines.h defines it).
    template <class ParseLine>
    std::size_t read_lines(detail::LineReader& lines, std::span<CanFrame> out,
                           std::span<std::uint64_t> numbers, ParseLine parse_line);
    // The resume_at() of every line-based format (detail/read_lines.h).
    template <class ParseLine>
    models::Expected<void> resume_lines(detail::LineReader& lines, ResumePoint point,
                                        ParseLine parse_line);
    // A text reader's resume_point(): where `lines` continues.
    static std::optional<ResumePoint> line_resume_point(const detail::LineReader& lines);
    models::Diagnostic cannot_resume(std::string why) const;

    void malformed(std::uint64_t line, int column, std::string_view message);
    void warning(std::uint64_t line, int column, std::string_view message);
    // The binary formats' forms: located by byte offset.
    void malformed_at(std::uint64_t offset, std::string_view message);
    void warning_at(std::uint64_t offset, std::string_view message);
    // Index of the bus called `name`, added on first sight; -1 when there are too many.
    int bus_index(std::string_view name);
    // The same for a bus the file numbers (a BLF, TRC or MDF4 channel): named by its
    // number in decimal, without building the name for every frame.
    int numbered_bus(std::uint32_t number);

    std::string file_;
    LogFormat format_;
    LogStats stats_;
    models::Diagnostics diagnostics_;
    std::vector<std::string> buses_;
    int last_bus_ = -1;
    std::vector<std::pair<std::uint32_t, int>> numbered_;  // channel number, bus index
    int error_column_ = 0;
    const char* error_message_ = "";
};

// Opens `path` ("-" = standard input, text formats only) with the reader its content
// needs (detect_log_format()).
models::Expected<std::unique_ptr<LogReader>> open_log(const std::filesystem::path& path);
models::Expected<std::unique_ptr<LogReader>> open_log(const std::filesystem::path& path,
                                                      LogFormat format);
// Reads a log held in memory (which must outlive the reader); `name` labels messages.
std::unique_ptr<LogReader> read_log_memory(std::string_view bytes, LogFormat format,
                                           std::string name = "<memory>");

}  // namespace fovea::adapters::can
