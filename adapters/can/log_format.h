#pragma once
// The CAN log formats Fovea reads, and how a log's first bytes tell which one it is
// (the content decides, never the file name: a BLF renamed to .log is still a BLF).

#include <optional>
#include <string_view>

namespace fovea::adapters::can {

enum class LogFormat { Candump, Asc, Trc, Blf, Mdf4 };

// "candump", "ASC", "TRC", "BLF", "MDF4".
std::string_view log_format_name(LogFormat format);
// The format named by `name` as a user writes it ("candump", "asc", "trc", "blf",
// "mdf4"/"mf4", any case); nullopt when it names none.
std::optional<LogFormat> parse_log_format(std::string_view name);
// Binary formats are located by byte offset, text formats by line and column.
inline bool is_binary(LogFormat format) {
    return format == LogFormat::Blf || format == LogFormat::Mdf4;
}

// The format of a log that starts with `head` (its first bytes, at least 64 when the
// file has them): BLF's "LOGG" file signature, MDF's "MDF     " or "UnFinMF " file
// identifier (ASAM MDF 4.1 section 5.3, ID block), PEAK TRC's leading ';' comment
// (";$FILEVERSION=..." from version 1.1 on, ";####..." in 1.0), Vector ASC's "date" or
// "base" header after blank lines, and candump otherwise.
LogFormat detect_log_format(std::string_view head);

}  // namespace fovea::adapters::can
