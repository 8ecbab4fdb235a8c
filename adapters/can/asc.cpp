#include "adapters/can/asc.h"

#include <cstring>

#include "adapters/can/detail/read_lines.h"

namespace fovea::adapters::can {

using detail::Cursor;
using detail::is_digit;

namespace {
// Flags of a CANFD line (the BLF CAN_FD_MESSAGE_64 bits that Vector writes there).
constexpr std::uint32_t kAscRemote = 0x0010;
constexpr std::uint32_t kAscFdf = 0x1000;

bool all_digits(std::string_view s) {
    if (s.empty()) return false;
    for (char ch : s)
        if (!is_digit(ch)) return false;
    return true;
}
}  // namespace

AscReader::AscReader(std::unique_ptr<detail::LineReader> lines, std::string file)
    : LogReader(std::move(file), LogFormat::Asc), lines_(std::move(lines)) {}

AscReader::Parsed AscReader::fail(const char* where, const char* message) {
    error_message_ = message;
    error_column_ = static_cast<int>(where - line_begin_) + 1;
    return Parsed::Malformed;
}

bool AscReader::parse_number(std::string_view token, std::uint32_t& out) const {
    if (!decimal_) return detail::parse_hex_u32(token, out);
    std::uint64_t v = 0;
    if (token.size() > 10 || !detail::parse_dec_u64(token, v) || v > 0xFFFFFFFFu) return false;
    out = static_cast<std::uint32_t>(v);
    return true;
}

// "123" standard or "1234567x" extended, in the file's base.
bool AscReader::parse_id(std::string_view token, CanFrame& f) {
    const bool extended = !token.empty() && (token.back() == 'x' || token.back() == 'X');
    if (extended) token.remove_suffix(1);
    std::uint32_t id = 0;
    if (!parse_number(token, id) || id > (extended ? 0x1FFFFFFFu : 0x7FFu)) return false;
    f.id = id;
    if (extended) f.flags |= CanFrame::kExtended;
    return true;
}

bool AscReader::set_bus(std::string_view channel, CanFrame& f) {
    const int bus = bus_index(channel);
    if (bus < 0) return false;
    f.bus = static_cast<std::uint16_t>(bus);
    return true;
}

AscReader::Parsed AscReader::parse_header(std::string_view first, Cursor& c) {
    if (first.starts_with("//")) return Parsed::Skip;
    if (first == "base") {
        const std::string_view base = c.token();
        if (base != "hex" && base != "dec")
            return fail(base.data(), "expected 'base hex' or 'base dec'");
        decimal_ = base == "dec";
        if (c.token() == "timestamps") {
            const std::string_view form = c.token();
            if (form != "absolute" && form != "relative")
                return fail(form.data(), "expected 'timestamps absolute' or 'timestamps relative'");
            relative_ = form == "relative";
        }
        return Parsed::Skip;
    }
    if (first == "Begin" || first == "End") {
        previous_ns_ = 0;
        return Parsed::Skip;
    }
    if (first == "date" || first == "internal" || first == "no") return Parsed::Skip;
    return fail(first.data(), "not an ASC line: expected a timestamp or a header keyword");
}

AscReader::Parsed AscReader::parse_classic(Cursor& c, std::string_view channel, CanFrame& f) {
    const std::string_view what = c.token();
    // Every ASC event names itself after the channel; nothing there is a line cut short
    // (the end of a log copied while it was written), not an event to skip.
    if (what.empty()) return fail(c.p, "a channel and no event after it (a line cut short?)");
    if (what == "ErrorFrame") {
        f.flags |= CanFrame::kError;
        return set_bus(channel, f) ? Parsed::Frame
                                   : fail(channel.data(), "too many channels (at most 256)");
    }
    if (!parse_id(what, f)) {
        // A number where the identifier goes is a frame with an identifier out of range
        // (or one cut short: "18EB" of "18EBFF00x"), not one of the named events.
        std::string_view digits = what;
        if (digits.back() == 'x' || digits.back() == 'X') digits.remove_suffix(1);
        if (std::uint32_t number = 0; parse_number(digits, number))
            return fail(what.data(), "the identifier is out of range (11 bits, or 29 bits with x)");
        return Parsed::Skip;  // a non-frame event: Statistic:, J1939TP, ...
    }
    if (!set_bus(channel, f)) return fail(channel.data(), "too many channels (at most 256)");
    const std::string_view direction = c.token();
    if (direction != "Rx" && direction != "Tx")
        return fail(direction.data(), "expected Rx or Tx after the identifier");
    const std::string_view kind = c.token();
    std::uint32_t dlc = 0;
    if (kind == "r") {
        f.flags |= CanFrame::kRemote;
        const std::string_view dlc_text = c.peek_token();
        if (parse_number(dlc_text, dlc) && dlc <= 15)
            f.len = static_cast<std::uint8_t>(dlc > 8 ? 8 : dlc);
        return Parsed::Frame;
    }
    if (kind != "d") return fail(kind.data(), "expected 'd' (data) or 'r' (remote)");
    const std::string_view dlc_text = c.token();
    if (!parse_number(dlc_text, dlc) || dlc > 64)
        return fail(dlc_text.data(), "expected the DLC (0..F) or a length up to 64");
    // DLC 9..15 on classic CAN still means 8 bytes (ISO 11898-1); above 15 it is a length.
    const std::uint32_t len = dlc <= 8 ? dlc : (dlc <= 15 ? 8 : dlc);
    if (len > 8) f.flags |= CanFrame::kFd;
    for (std::uint32_t i = 0; i < len; ++i) {
        const std::string_view byte = c.token();
        std::uint32_t v = 0;
        if (!parse_number(byte, v) || v > 255)
            return fail(byte.empty() ? c.p : byte.data(), "fewer data bytes than the DLC says");
        f.data[i] = static_cast<std::uint8_t>(v);
    }
    f.len = static_cast<std::uint8_t>(len);
    return Parsed::Frame;
}

AscReader::Parsed AscReader::parse_fd(Cursor& c, CanFrame& f) {
    const std::string_view channel = c.token();
    if (!all_digits(channel))
        return fail(channel.empty() ? c.p : channel.data(),
                    "expected the channel number after CANFD");
    if (!set_bus(channel, f)) return fail(channel.data(), "too many channels (at most 256)");
    const std::string_view direction = c.token();
    if (direction != "Rx" && direction != "Tx")
        return fail(direction.empty() ? c.p : direction.data(),
                    "expected Rx or Tx after the channel");
    const std::string_view id = c.token();
    if (id == "ErrorFrame") {
        f.flags |= CanFrame::kError | CanFrame::kFd;
        return Parsed::Frame;
    }
    if (!parse_id(id, f)) return fail(id.empty() ? c.p : id.data(), "expected a CAN identifier");
    std::string_view brs = c.token();
    if (brs != "0" && brs != "1") brs = c.token();  // skip the symbolic message name
    const std::string_view esi = c.token();
    if ((brs != "0" && brs != "1") || (esi != "0" && esi != "1"))
        return fail(brs.empty() ? c.p : brs.data(), "expected the BRS and ESI flags (0 or 1)");
    const std::string_view dlc_text = c.token();
    const std::string_view len_text = c.token();
    std::uint32_t dlc = 0;
    std::uint64_t len = 0;
    if (!detail::parse_hex_u32(dlc_text, dlc) || dlc > 15)
        return fail(dlc_text.empty() ? c.p : dlc_text.data(), "expected the DLC (hex 0..F)");
    if (!detail::parse_dec_u64(len_text, len) || len > 64)
        return fail(len_text.empty() ? c.p : len_text.data(), "expected the data length (0..64)");
    for (std::uint64_t i = 0; i < len; ++i) {
        const std::string_view byte = c.token();
        std::uint32_t v = 0;
        if (!parse_number(byte, v) || v > 255)
            return fail(byte.empty() ? c.p : byte.data(),
                        "fewer data bytes than the data length says");
        f.data[i] = static_cast<std::uint8_t>(v);
    }
    f.len = static_cast<std::uint8_t>(len);
    if (brs == "1") f.flags |= CanFrame::kBrs;
    if (esi == "1") f.flags |= CanFrame::kEsi;
    // After the data: message duration, bit count, flags, CRC. The flags tell a classic
    // frame on an FD channel (no FDF) from an FD frame.
    c.token();
    c.token();
    std::uint32_t flags = 0;
    const bool has_flags = detail::parse_hex_u32(c.token(), flags);
    if (has_flags && (flags & kAscRemote) && !(flags & kAscFdf)) {
        f.flags = static_cast<std::uint8_t>(f.flags & CanFrame::kExtended) | CanFrame::kRemote;
        f.len = static_cast<std::uint8_t>(dlc > 8 ? 8 : dlc);
        return Parsed::Frame;
    }
    const bool fd =
        !has_flags || (flags & kAscFdf) || len > 8 || (f.flags & (CanFrame::kBrs | CanFrame::kEsi));
    if (fd) f.flags |= CanFrame::kFd;
    return Parsed::Frame;
}

AscReader::Parsed AscReader::parse_line(std::string_view line, CanFrame& f) {
    line_begin_ = line.data();
    Cursor c(line);
    const std::string_view first = c.token();
    if (first.empty()) return Parsed::Skip;
    // A time before the first frame's (fovea convert writes frames a kernel delivered a
    // few microseconds out of order that way) is negative.
    const bool time =
        is_digit(first[0]) || (first.size() > 1 && first[0] == '-' && is_digit(first[1]));
    if (!time) return parse_header(first, c);
    std::int64_t t = 0;
    if (!detail::parse_seconds_ns(first, t))
        return fail(first.data(), "the timestamp must be seconds.fraction");
    if (relative_) t += previous_ns_;
    previous_ns_ = t;
    f.t_ns = t;
    f.id = 0;
    f.len = 0;
    f.flags = 0;
    f.bus = 0;
    std::memset(f.data.data(), 0, f.data.size());
    const std::string_view second = c.token();
    if (second.empty()) return fail(c.p, "a timestamp and no event after it (a line cut short?)");
    if (second == "CANFD") return parse_fd(c, f);
    if (all_digits(second)) return parse_classic(c, second, f);
    return Parsed::Skip;  // "Start of measurement", "CAN 1 Status:...", system variables
}

std::optional<ResumePoint> AscReader::resume_point() const {
    auto point = line_resume_point(*lines_);
    // Relative timestamps: the next line's time adds up those of all the lines before,
    // which the point carries as the last line's time.
    if (point && relative_) point->time_ns = previous_ns_;
    return point;
}

models::Expected<void> AscReader::resume_at(ResumePoint point) {
    auto resumed = resume_lines(
        *lines_, point, [this](std::string_view line, CanFrame& f) { return parse_line(line, f); });
    // After the header's lines, which set their own times: the next line counts from the
    // point's time.
    if (resumed && relative_ && point.offset != 0) previous_ns_ = point.time_ns;
    return resumed;
}

std::size_t AscReader::read(std::span<CanFrame> out, std::span<std::uint64_t> lines) {
    return read_lines(*lines_, out, lines,
                      [this](std::string_view line, CanFrame& f) { return parse_line(line, f); });
}

}  // namespace fovea::adapters::can
