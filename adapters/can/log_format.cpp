#include "adapters/can/log_format.h"

#include <string>

namespace fovea::adapters::can {

std::string_view log_format_name(LogFormat format) {
    switch (format) {
        case LogFormat::Candump:
            return "candump";
        case LogFormat::Asc:
            return "ASC";
        case LogFormat::Trc:
            return "TRC";
        case LogFormat::Blf:
            return "BLF";
        case LogFormat::Mdf4:
            return "MDF4";
    }
    return "?";
}

std::optional<LogFormat> parse_log_format(std::string_view name) {
    std::string lower(name);
    for (char& ch : lower) ch = static_cast<char>(ch >= 'A' && ch <= 'Z' ? ch - 'A' + 'a' : ch);
    if (lower == "candump" || lower == "log") return LogFormat::Candump;
    if (lower == "asc") return LogFormat::Asc;
    if (lower == "trc") return LogFormat::Trc;
    if (lower == "blf") return LogFormat::Blf;
    if (lower == "mdf4" || lower == "mf4" || lower == "mdf") return LogFormat::Mdf4;
    return std::nullopt;
}

LogFormat detect_log_format(std::string_view head) {
    if (head.starts_with("LOGG")) return LogFormat::Blf;
    if (head.starts_with("MDF     ") || head.starts_with("UnFinMF ")) return LogFormat::Mdf4;
    if (head.starts_with("\xEF\xBB\xBF")) head.remove_prefix(3);  // a UTF-8 BOM
    while (!head.empty() &&
           (head[0] == ' ' || head[0] == '\t' || head[0] == '\r' || head[0] == '\n'))
        head.remove_prefix(1);
    // candump comments start with '#', ASC comments with "//": ';' is TRC's alone.
    if (head.starts_with(";")) return LogFormat::Trc;
    if (head.starts_with("date ") || head.starts_with("base ")) return LogFormat::Asc;
    return LogFormat::Candump;
}

}  // namespace fovea::adapters::can
