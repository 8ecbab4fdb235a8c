#pragma once
// Streaming readers of CAN logs (candump, Vector ASC): frames come out in file order,
// a batch at a time, and every line that is not a frame is either skipped on purpose
// (comments, headers, status and statistics events: counted as `skipped`) or reported
// as malformed with its line and column (counted, located, and reading continues).
//
// Usage:
//   auto reader = open_log("drive.log");          // by extension/content: .asc = ASC
//   if (!reader) { print(reader.error().str()); }
//   std::array<CanFrame, 256> batch;
//   while (std::size_t n = (*reader)->read(batch)) { ... }
//   (*reader)->diagnostics();  (*reader)->stats();
//
// Frames carry `bus` = index into bus_names() (the candump interface or the ASC
// channel, in order of first appearance). Times: candump gives the capture time
// (ns since the epoch, or since the start for relative timestamps); ASC gives the time
// since the start of measurement.
// Thread contract: a reader is used by one thread at a time.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "adapters/can/frame.h"
#include "models/diagnostic.h"
#include "models/expected.h"

namespace fovea::adapters::can {

namespace detail {
class LineReader;
}

struct LogStats {
    std::uint64_t lines = 0;      // lines read
    std::uint64_t frames = 0;     // frames delivered
    std::uint64_t skipped = 0;    // blank, comment, header, status and statistics lines
    std::uint64_t malformed = 0;  // lines that are not frames although they should be
    std::uint64_t bytes = 0;      // bytes read from the file
};

enum class LogFormat { Candump, Asc };

class LogReader {
  public:
    virtual ~LogReader() = default;

    // Fills `out` from the front with the next frames; returns how many (0: the end).
    // When `lines` is not empty (it must then be as long as `out`), lines[i] is the
    // 1-based line number out[i] was read from.
    virtual std::size_t read(std::span<CanFrame> out, std::span<std::uint64_t> lines = {}) = 0;

    const LogStats& stats() const { return stats_; }
    // The located problems: the first kMaxDiagnostics of them (stats().malformed counts all).
    const models::Diagnostics& diagnostics() const { return diagnostics_; }
    const std::vector<std::string>& bus_names() const { return buses_; }
    // Set when reading the file failed part way (the frames before were read).
    virtual std::error_code io_error() const = 0;

    static constexpr std::size_t kMaxDiagnostics = 1000;
    static constexpr std::size_t kMaxBuses = 256;

  protected:
    explicit LogReader(std::string file) : file_(std::move(file)) {}

    // What a format's line parser makes of a line; a Malformed one leaves its column
    // and message in error_column_ and error_message_.
    enum class Parsed { Frame, Skip, Malformed };
    // The read() of every line-based format: lines of `lines` through `parse_line`
    // into `out`, counted, skipped or reported (detail/read_lines.h defines it).
    template <class ParseLine>
    std::size_t read_lines(detail::LineReader& lines, std::span<CanFrame> out,
                           std::span<std::uint64_t> numbers, ParseLine parse_line);

    void malformed(std::uint64_t line, int column, std::string_view message);
    void warning(std::uint64_t line, int column, std::string_view message);
    // Index of the bus called `name`, added on first sight; -1 when there are too many.
    int bus_index(std::string_view name);

    std::string file_;
    LogStats stats_;
    models::Diagnostics diagnostics_;
    std::vector<std::string> buses_;
    int last_bus_ = -1;
    int error_column_ = 0;
    const char* error_message_ = "";
};

// Opens `path` ("-" = standard input) with the reader its format needs: ASC for
// ".asc" files or content that starts like ASC ("date", "base"), candump otherwise.
models::Expected<std::unique_ptr<LogReader>> open_log(const std::filesystem::path& path);
models::Expected<std::unique_ptr<LogReader>> open_log(const std::filesystem::path& path,
                                                      LogFormat format);
// Reads a log held in memory (which must outlive the reader); `name` labels messages.
std::unique_ptr<LogReader> read_log_memory(std::string_view text, LogFormat format,
                                           std::string name = "<memory>");

}  // namespace fovea::adapters::can
