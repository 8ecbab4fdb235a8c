#include "adapters/can/candump.h"

#include <cstring>

#include "adapters/can/detail/civil_time.h"
#include "adapters/can/detail/read_lines.h"

namespace fovea::adapters::can {

using detail::Cursor;
using detail::hex_value;
using detail::is_digit;

CandumpReader::CandumpReader(std::unique_ptr<detail::LineReader> lines, std::string file)
    : LogReader(std::move(file), LogFormat::Candump), lines_(std::move(lines)) {}

namespace {

bool fixed_digits(std::string_view s, std::size_t at, std::size_t n, unsigned& out) {
    if (at + n > s.size()) return false;
    out = 0;
    for (std::size_t i = at; i < at + n; ++i) {
        if (!is_digit(s[i])) return false;
        out = out * 10 + static_cast<unsigned>(s[i] - '0');
    }
    return true;
}

// candump -t A: "2018-11-29 16:38:53.000838", local time of the recording host; read
// as UTC because the log does not say which zone it was.
bool parse_calendar_time(std::string_view s, std::int64_t& out) {
    unsigned y, mo, d, h, mi, sec;
    if (!fixed_digits(s, 0, 4, y) || s[4] != '-' || !fixed_digits(s, 5, 2, mo) || s[7] != '-' ||
        !fixed_digits(s, 8, 2, d) || s[10] != ' ' || !fixed_digits(s, 11, 2, h) || s[13] != ':' ||
        !fixed_digits(s, 14, 2, mi) || s[16] != ':' || !fixed_digits(s, 17, 2, sec))
        return false;
    if (mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || sec > 60) return false;
    std::int64_t frac = 0;
    if (s.size() > 19) {
        if (s[19] != '.' || !detail::parse_seconds_ns(s.substr(18), frac)) return false;
        frac -= static_cast<std::int64_t>(s[18] - '0') * 1'000'000'000;
    }
    const std::int64_t days = detail::days_from_civil(y, mo, d);
    out = ((days * 24 + h) * 60 + mi) * 60'000'000'000LL + sec * 1'000'000'000LL + frac;
    return true;
}

}  // namespace

CandumpReader::Parsed CandumpReader::parse_compact(std::string_view token, CanFrame& f) {
    const auto hash = token.find('#');
    const std::string_view id_text = token.substr(0, hash);
    std::uint32_t id = 0;
    if ((id_text.size() != 3 && id_text.size() != 8) || !detail::parse_hex_u32(id_text, id)) {
        error_message_ =
            "the identifier must be 3 (standard) or 8 (extended) hex digits before '#'";
        error_column_ = static_cast<int>(token.data() - lines_begin_) + 1;
        return Parsed::Malformed;
    }
    if (id_text.size() == 3) {
        if (id > 0x7FF) {
            error_message_ = "a standard identifier is at most 7FF";
            error_column_ = static_cast<int>(token.data() - lines_begin_) + 1;
            return Parsed::Malformed;
        }
    } else if (id & 0x20000000u) {  // CAN_ERR_FLAG: the rest are CAN_ERR_* class bits
        f.flags |= CanFrame::kError;
        id &= 0x1FFFFFFFu;
    } else if (id > 0x1FFFFFFFu) {
        error_message_ = "an extended identifier is at most 1FFFFFFF";
        error_column_ = static_cast<int>(token.data() - lines_begin_) + 1;
        return Parsed::Malformed;
    } else {
        f.flags |= CanFrame::kExtended;
    }
    f.id = id;
    const char* p = token.data() + hash + 1;
    const char* end = token.data() + token.size();
    auto fail = [&](const char* where, const char* message) {
        error_message_ = message;
        error_column_ = static_cast<int>(where - lines_begin_) + 1;
        return Parsed::Malformed;
    };
    std::size_t max_len = 8;
    if (p < end && (*p == 'R' || *p == 'r')) {
        f.flags |= CanFrame::kRemote;
        ++p;
        if (p < end && *p >= '0' && *p <= '8') f.len = static_cast<std::uint8_t>(*p++ - '0');
        if (p + 1 < end && *p == '_' && hex_value(p[1]) >= 0) p += 2;  // len8_dlc: DLC 9..15
        return p == end ? Parsed::Frame : fail(p, "unexpected characters after a remote frame");
    }
    if (p < end && *p == '#') {
        f.flags |= CanFrame::kFd;
        if (++p >= end || hex_value(*p) < 0)
            return fail(p, "a CAN FD frame needs a flags digit after '##'");
        const int fd_flags = hex_value(*p++);
        if (fd_flags & 1) f.flags |= CanFrame::kBrs;  // CANFD_BRS
        if (fd_flags & 2) f.flags |= CanFrame::kEsi;  // CANFD_ESI
        if (fd_flags & 4) f.flags |= CanFrame::kFdf;  // CANFD_FDF
        max_len = 64;
    }
    std::size_t len = 0;
    while (p < end) {
        if (*p == '.') {  // optional byte separators
            ++p;
            continue;
        }
        if (*p == '_' && len == 8 && max_len == 8 && p + 1 < end && hex_value(p[1]) >= 9) {
            p += 2;  // len8_dlc suffix of a classic 8-byte frame
            break;
        }
        const int hi = hex_value(*p);
        const int lo = p + 1 < end ? hex_value(p[1]) : -1;
        if (hi < 0 || lo < 0) return fail(p, "data must be pairs of hex digits");
        if (len == max_len)
            return fail(p, max_len == 8 ? "a classic CAN frame has at most 8 data bytes"
                                        : "a CAN FD frame has at most 64 data bytes");
        f.data[len++] = static_cast<std::uint8_t>(hi << 4 | lo);
        p += 2;
    }
    if (p != end) return fail(p, "unexpected characters after the data");
    f.len = static_cast<std::uint8_t>(len);
    return Parsed::Frame;
}

CandumpReader::Parsed CandumpReader::parse_default_form(Cursor& c, std::string_view id_text,
                                                        CanFrame& f) {
    auto fail = [&](const char* where, const char* message) {
        error_message_ = message;
        error_column_ = static_cast<int>(where - lines_begin_) + 1;
        return Parsed::Malformed;
    };
    std::uint32_t id = 0;
    if ((id_text.size() != 3 && id_text.size() != 8) || !detail::parse_hex_u32(id_text, id))
        return fail(id_text.data(), "expected 'ID#DATA' or 'ID [LEN] DATA' after the interface");
    if (id_text.size() == 8) {
        if (id & 0x20000000u) {
            f.flags |= CanFrame::kError;
            id &= 0x1FFFFFFFu;
        } else if (id > 0x1FFFFFFFu) {
            return fail(id_text.data(), "an extended identifier is at most 1FFFFFFF");
        } else {
            f.flags |= CanFrame::kExtended;
        }
    } else if (id > 0x7FF) {
        return fail(id_text.data(), "a standard identifier is at most 7FF");
    }
    f.id = id;
    const std::string_view len_text = c.token();
    // "[8]" classic, "[08]" or "[64]" CAN FD (candump prints FD lengths with two digits).
    if (len_text.size() < 3 || len_text.size() > 4 || len_text.front() != '[' ||
        len_text.back() != ']')
        return fail(len_text.data(), "expected the length in brackets, like [8]");
    std::uint64_t len = 0;
    if (!detail::parse_dec_u64(len_text.substr(1, len_text.size() - 2), len))
        return fail(len_text.data() + 1, "the length must be a decimal number");
    const bool fd = len_text.size() == 4;
    if (len > (fd ? 64u : 8u))
        return fail(len_text.data() + 1, fd ? "a CAN FD frame has at most 64 data bytes"
                                            : "a classic CAN frame has at most 8 data bytes");
    if (fd) f.flags |= CanFrame::kFd;
    if (c.peek_token() == "remote") {
        f.flags |= CanFrame::kRemote;
        f.len = static_cast<std::uint8_t>(len);
        return Parsed::Frame;
    }
    std::size_t n = 0;
    for (;;) {
        const std::string_view byte = c.peek_token();
        if (byte.size() != 2 || hex_value(byte[0]) < 0 || hex_value(byte[1]) < 0) break;
        c.token();
        if (n == len) return fail(byte.data(), "more data bytes than the length says");
        f.data[n++] = static_cast<std::uint8_t>(hex_value(byte[0]) << 4 | hex_value(byte[1]));
    }
    if (n != len) return fail(c.p, "fewer data bytes than the length says");
    f.len = static_cast<std::uint8_t>(len);
    return Parsed::Frame;  // what follows (ASCII dump, ERRORFRAME) is candump's commentary
}

CandumpReader::Parsed CandumpReader::parse_line(std::string_view line, CanFrame& f) {
    lines_begin_ = line.data();
    Cursor c(line);
    c.skip_spaces();
    if (c.done() || *c.p == '#') return Parsed::Skip;
    f.t_ns = 0;
    f.id = 0;
    f.len = 0;
    f.flags = 0;
    std::memset(f.data.data(), 0, f.data.size());
    auto fail = [&](const char* where, const char* message) {
        error_message_ = message;
        error_column_ = static_cast<int>(where - lines_begin_) + 1;
        return Parsed::Malformed;
    };
    if (*c.p == '(') {
        const char* close =
            static_cast<const char*>(std::memchr(c.p, ')', static_cast<std::size_t>(c.end - c.p)));
        if (!close) return fail(c.p, "the timestamp has no closing ')'");
        const std::string_view ts(c.p + 1, static_cast<std::size_t>(close - c.p - 1));
        const bool ok = ts.size() > 4 && ts[4] == '-' ? parse_calendar_time(ts, f.t_ns)
                                                      : detail::parse_seconds_ns(ts, f.t_ns);
        if (!ok) return fail(c.p + 1, "the timestamp must be (seconds.fraction)");
        c.p = close + 1;
    }
    const std::string_view iface = c.token();
    if (iface.empty()) return fail(c.p, "missing the interface name");
    const int bus = bus_index(iface);
    if (bus < 0) return fail(iface.data(), "too many interfaces in one log (at most 256)");
    f.bus = static_cast<std::uint16_t>(bus);
    const std::string_view frame = c.token();
    if (frame.empty()) return fail(c.p, "missing the frame after the interface");
    if (frame.find('#') != std::string_view::npos) return parse_compact(frame, f);
    return parse_default_form(c, frame, f);
}

std::optional<ResumePoint> CandumpReader::resume_point() const {
    return line_resume_point(*lines_);
}

models::Expected<void> CandumpReader::resume_at(ResumePoint point) {
    return resume_lines(*lines_, point,
                        [this](std::string_view line, CanFrame& f) { return parse_line(line, f); });
}

std::size_t CandumpReader::read(std::span<CanFrame> out, std::span<std::uint64_t> lines) {
    return read_lines(*lines_, out, lines,
                      [this](std::string_view line, CanFrame& f) { return parse_line(line, f); });
}

// ---- writing -------------------------------------------------------------------------

namespace {
constexpr char kHexUpper[] = "0123456789ABCDEF";

char* put_hex(char* p, std::uint32_t v, int digits) {
    for (int i = digits - 1; i >= 0; --i) p[i] = kHexUpper[v & 0xF], v >>= 4;
    return p + digits;
}

char* put_decimal(char* p, std::uint64_t v, int min_digits) {
    char tmp[24];
    int n = 0;
    do tmp[n++] = static_cast<char>('0' + v % 10), v /= 10;
    while (v);
    while (n < min_digits) tmp[n++] = '0';
    while (n) *p++ = tmp[--n];
    return p;
}
}  // namespace

std::size_t format_candump_line(const CanFrame& f, std::string_view interface, char* out) {
    char* p = out;
    std::int64_t sec = f.t_ns / 1'000'000'000, rem = f.t_ns % 1'000'000'000;
    if (rem < 0) rem += 1'000'000'000, --sec;
    *p++ = '(';
    if (sec < 0) *p++ = '-', sec = -sec;  // only for negative times, which capture never gives
    p = put_decimal(p, static_cast<std::uint64_t>(sec), 10);
    *p++ = '.';
    p = put_decimal(p, static_cast<std::uint64_t>(rem / 1000), 6);
    *p++ = ')';
    *p++ = ' ';
    interface = interface.substr(0, kMaxInterfaceName);
    std::memcpy(p, interface.data(), interface.size());
    p += interface.size();
    *p++ = ' ';
    if (f.error())
        p = put_hex(p, 0x20000000u | (f.id & 0x1FFFFFFFu), 8);
    else if (f.extended())
        p = put_hex(p, f.id & 0x1FFFFFFFu, 8);
    else
        p = put_hex(p, f.id & 0x7FFu, 3);
    *p++ = '#';
    if (f.remote() && !f.fd()) {
        *p++ = 'R';
        if (f.len > 0 && f.len <= 8) *p++ = static_cast<char>('0' + f.len);
    } else {
        std::size_t len = f.len;
        if (f.fd()) {
            *p++ = '#';
            // The flags byte as the kernel gave it (candump prints canfd_frame.flags).
            *p++ = kHexUpper[((f.flags & CanFrame::kBrs) ? 1 : 0) |
                             ((f.flags & CanFrame::kEsi) ? 2 : 0) |
                             ((f.flags & CanFrame::kFdf) ? 4 : 0)];
            len = len > 64 ? 64 : len;
        } else {
            len = len > 8 ? 8 : len;
        }
        for (std::size_t i = 0; i < len; ++i) {
            *p++ = kHexUpper[f.data[i] >> 4];
            *p++ = kHexUpper[f.data[i] & 0xF];
        }
    }
    *p++ = '\n';
    return static_cast<std::size_t>(p - out);
}

void append_candump_line(std::string& out, const CanFrame& f, std::string_view interface) {
    char line[kMaxCandumpLine];
    out.append(line, format_candump_line(f, interface, line));
}

bool CandumpWriter::write(const CanFrame& f, std::string_view interface) {
    char line[kMaxCandumpLine];
    const std::size_t n = format_candump_line(f, interface, line);
    if (std::fwrite(line, 1, n, file_) != n) {
        ++failed_;
        return false;
    }
    ++written_;
    return true;
}

bool CandumpWriter::comment(std::string_view text) {
    std::string line = "# ";
    for (char ch : text)
        line += ch == '\n' || ch == '\r' ? ' ' : ch;  // one line, whatever it holds
    line += '\n';
    return std::fwrite(line.data(), 1, line.size(), file_) == line.size();
}

bool CandumpWriter::flush() {
    return std::fflush(file_) == 0;
}

}  // namespace fovea::adapters::can
