#include "adapters/can/trc.h"

#include <cstring>

#include "adapters/can/detail/read_lines.h"

namespace fovea::adapters::can {

using detail::Cursor;

namespace {

enum class Kind { Classic, Fd, Remote, Error, Skip, Unknown };

// 2.x message types (PEAK TRC 2.0, section "Message types").
Kind kind_of(std::string_view type, std::uint8_t& fd_flags) {
    fd_flags = 0;
    if (type == "DT") return Kind::Classic;
    if (type == "FD") return Kind::Fd;
    if (type == "FB") return fd_flags = CanFrame::kBrs, Kind::Fd;
    if (type == "FE") return fd_flags = CanFrame::kEsi, Kind::Fd;
    if (type == "BI") return fd_flags = CanFrame::kBrs | CanFrame::kEsi, Kind::Fd;
    if (type == "RR") return Kind::Remote;
    if (type == "ER") return Kind::Error;
    if (type == "ST" || type == "EC" || type == "EV") return Kind::Skip;
    return Kind::Unknown;
}

bool parse_small(std::string_view token, std::uint32_t limit, std::uint32_t& out) {
    std::uint64_t v = 0;
    if (!detail::parse_dec_u64(token, v) || v > limit) return false;
    out = static_cast<std::uint32_t>(v);
    return true;
}

// The default column orders when a 2.x file has no ";$COLUMNS=" line.
constexpr std::string_view kColumns20 = "NOTIdlD";
constexpr std::string_view kColumns21 = "NOTBIdRLD";

}  // namespace

TrcReader::TrcReader(std::unique_ptr<detail::LineReader> lines, std::string file)
    : LogReader(std::move(file), LogFormat::Trc), lines_(std::move(lines)) {}

TrcReader::Parsed TrcReader::fail(const char* where, const char* message) {
    error_message_ = message;
    error_column_ = static_cast<int>(where - line_begin_) + 1;
    return Parsed::Malformed;
}

bool TrcReader::parse_time(std::string_view token, CanFrame& f) {
    std::int64_t ms_as_ns = 0;  // the offset is in milliseconds
    if (token.empty() || token[0] == '-' || !detail::parse_seconds_ns(token, ms_as_ns))
        return false;
    f.t_ns = ms_as_ns / 1000;
    return true;
}

bool TrcReader::parse_id(std::string_view token, CanFrame& f) {
    std::uint32_t id = 0;
    const bool extended = token.size() > 4;  // standard IDs are written with 4 digits
    if (!detail::parse_hex_u32(token, id) || id > (extended ? 0x1FFFFFFFu : 0x7FFu)) return false;
    f.id = id;
    if (extended) f.flags |= CanFrame::kExtended;
    return true;
}

bool TrcReader::set_bus(std::string_view token, CanFrame& f) {
    std::uint32_t number = 0;
    if (!parse_small(token, 0xFFFF, number)) return false;
    const int bus = numbered_bus(number);
    if (bus < 0) return false;
    f.bus = static_cast<std::uint16_t>(bus);
    return true;
}

TrcReader::Parsed TrcReader::parse_header(std::string_view line) {
    const std::size_t start = line.find(';');
    std::string_view rest = line.substr(start + 1);
    if (rest.starts_with("$FILEVERSION=")) {
        const std::string_view v = rest.substr(13, 3);
        if (saw_frame_) return fail(rest.data(), "the file version must come before any frame");
        if (v == "1.1")
            version_ = 11;
        else if (v == "1.2")
            version_ = 12;
        else if (v == "1.3")
            version_ = 13;
        else if (v == "2.0")
            version_ = 20;
        else if (v == "2.1")
            version_ = 21;
        else
            return fail(rest.data() + 13, "unknown TRC file version (1.1, 1.2, 1.3, 2.0 or 2.1)");
        const std::string_view defaults = version_ == 20 ? kColumns20 : kColumns21;
        if (version_ >= 20 && column_count_ == 0) {
            std::copy(defaults.begin(), defaults.end(), columns_.begin());
            column_count_ = defaults.size();
        }
        return Parsed::Skip;
    }
    if (rest.starts_with("$COLUMNS=")) {
        rest.remove_prefix(9);
        while (!rest.empty() && detail::is_space(rest.back())) rest.remove_suffix(1);
        column_count_ = 0;
        bool time = false, type = false;
        for (std::size_t i = 0; i < rest.size(); ++i) {
            const char c = rest[i];
            if (c == ',') continue;
            if (std::strchr("NOTBIdRLlD", c) == nullptr || column_count_ == columns_.size())
                return fail(rest.data() + i,
                            "unknown column letter (N, O, T, B, I, d, R, L, l, D)");
            time |= c == 'O';
            type |= c == 'T';
            columns_[column_count_++] = c;
        }
        if (!time || !type)
            return fail(rest.data(), "the columns must include O (time) and T (type)");
        return Parsed::Skip;
    }
    return Parsed::Skip;
}

TrcReader::Parsed TrcReader::parse_data(Cursor& c, std::uint32_t length, CanFrame& f) {
    for (std::uint32_t i = 0; i < length; ++i) {
        const std::string_view byte = c.token();
        std::uint32_t v = 0;
        if (byte.size() != 2 || !detail::parse_hex_u32(byte, v))
            return fail(byte.empty() ? c.p : byte.data(),
                        "fewer data bytes than the length says (pairs of hex digits)");
        f.data[i] = static_cast<std::uint8_t>(v);
    }
    f.len = static_cast<std::uint8_t>(length);
    return Parsed::Frame;
}

// 1.x: "N)" time [bus] [type] id [reserved] dlc data|RTR.
TrcReader::Parsed TrcReader::parse_v1(Cursor& c, CanFrame& f) {
    const std::string_view time = c.token();
    if (!parse_time(time, f))
        return fail(time.empty() ? c.p : time.data(), "expected the time offset in ms");
    if (version_ >= 12) {
        const std::string_view bus = c.token();
        if (!set_bus(bus, f))
            return fail(bus.empty() ? c.p : bus.data(), "expected the bus number");
    } else if (!set_bus("1", f)) {
        return fail(c.p, "too many buses (at most 256)");
    }
    if (version_ >= 11) {
        const std::string_view type = c.token();
        if (type == "Warng") return Parsed::Skip;  // a status line
        if (type == "Error") {
            f.flags = CanFrame::kError;
            return Parsed::Frame;
        }
        if (type != "Rx" && type != "Tx")
            return fail(type.empty() ? c.p : type.data(),
                        "expected the message type (Rx, Tx, Warng or Error)");
    }
    const std::string_view id = c.token();
    if (version_ == 10 && id == "FFFFFFFF") return Parsed::Skip;  // 1.0's status lines
    if (!parse_id(id, f))
        return fail(id.empty() ? c.p : id.data(),
                    "expected the identifier in hex (4 digits standard up to 7FF, 8 extended)");
    if (version_ >= 13) c.token();  // reserved
    const std::string_view dlc_text = c.token();
    std::uint32_t dlc = 0;
    if (!parse_small(dlc_text, 15, dlc))
        return fail(dlc_text.empty() ? c.p : dlc_text.data(), "expected the DLC (0..15)");
    const std::uint32_t length = dlc > 8 ? 8 : dlc;
    if (c.peek_token() == "RTR") {
        f.flags |= CanFrame::kRemote;
        f.len = static_cast<std::uint8_t>(length);
        return Parsed::Frame;
    }
    return parse_data(c, length, f);
}

// 2.x: the columns in the order ";$COLUMNS=" gives; the first token is column 0's.
TrcReader::Parsed TrcReader::parse_v2(Cursor& c, std::string_view first, CanFrame& f) {
    Kind kind = Kind::Unknown;
    std::uint8_t fd_flags = 0;
    bool have_bus = false, have_time = false;
    std::uint32_t length = 0;
    for (std::size_t column = 0; column < column_count_; ++column) {
        const char letter = columns_[column];
        if (letter == 'D') break;  // the data bytes come last
        const std::string_view token = column == 0 ? first : c.token();
        const char* where = token.empty() ? c.p : token.data();
        if (kind == Kind::Error && letter != 'B' && letter != 'O') continue;
        switch (letter) {
            case 'O':
                if (!parse_time(token, f)) return fail(where, "expected the time offset in ms");
                have_time = true;
                break;
            case 'T':
                kind = kind_of(token, fd_flags);
                if (kind == Kind::Skip) return Parsed::Skip;
                if (kind == Kind::Unknown)
                    return fail(where,
                                "unknown message type (DT, FD, FB, FE, BI, RR, ER, ST, EC, EV)");
                if (kind == Kind::Error) f.flags = CanFrame::kError;
                if (kind == Kind::Fd) f.flags |= CanFrame::kFd | fd_flags;
                if (kind == Kind::Remote) f.flags |= CanFrame::kRemote;
                break;
            case 'B':
                // An error frame's line may hold no bus number: it is then on bus 1.
                have_bus = set_bus(token, f);
                if (!have_bus && kind != Kind::Error) return fail(where, "expected the bus number");
                break;
            case 'I':
                if (!parse_id(token, f))
                    return fail(where,
                                "expected the identifier in hex (4 digits standard up to "
                                "7FF, 8 extended)");
                break;
            case 'd':
                if (token != "Rx" && token != "Tx") return fail(where, "expected Rx or Tx");
                break;
            case 'L': {
                std::uint32_t dlc = 0;
                if (!parse_small(token, 15, dlc)) return fail(where, "expected the DLC (0..15)");
                length = kind == Kind::Fd ? detail::kDlcToLength[dlc] : (dlc > 8 ? 8 : dlc);
                break;
            }
            case 'l':
                if (!parse_small(token, kind == Kind::Fd ? 64 : 8, length))
                    return fail(where, kind == Kind::Fd ? "expected the data length (0..64)"
                                                        : "expected the data length (0..8)");
                break;
            default:
                break;  // N, R
        }
    }
    if (!have_time) return fail(c.p, "the line ends before the time offset");
    if (kind == Kind::Unknown) return fail(c.p, "the line ends before the message type");
    if (!have_bus && !set_bus("1", f)) return fail(c.p, "too many buses (at most 256)");
    if (kind == Kind::Error) return Parsed::Frame;
    if (kind == Kind::Remote) {
        f.len = static_cast<std::uint8_t>(length);
        return Parsed::Frame;
    }
    return parse_data(c, length, f);
}

TrcReader::Parsed TrcReader::parse_line(std::string_view line, CanFrame& f) {
    line_begin_ = line.data();
    Cursor c(line);
    const std::string_view first = c.token();
    if (first.empty()) return Parsed::Skip;
    if (first[0] == ';') return parse_header(line);
    saw_frame_ = true;
    f.t_ns = 0;
    f.id = 0;
    f.len = 0;
    f.flags = 0;
    f.bus = 0;
    std::memset(f.data.data(), 0, f.data.size());
    if (version_ >= 20) return parse_v2(c, first, f);
    if (first.size() < 2 || first.back() != ')')
        return fail(first.data(), "expected the message number 'N)' (a TRC 1.x frame line)");
    return parse_v1(c, f);
}

std::optional<ResumePoint> TrcReader::resume_point() const {
    return line_resume_point(*lines_);
}

models::Expected<void> TrcReader::resume_at(ResumePoint point) {
    return resume_lines(*lines_, point,
                        [this](std::string_view line, CanFrame& f) { return parse_line(line, f); });
}

std::size_t TrcReader::read(std::span<CanFrame> out, std::span<std::uint64_t> lines) {
    return read_lines(*lines_, out, lines,
                      [this](std::string_view line, CanFrame& f) { return parse_line(line, f); });
}

}  // namespace fovea::adapters::can
