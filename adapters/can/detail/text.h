#pragma once
// Small, allocation-free scanning helpers shared by the log readers and the DBC
// tokenizer: table-driven hex digits, decimal integers and fractions.

#include <array>
#include <cstdint>
#include <string_view>

namespace fovea::adapters::can::detail {

// kHexValue[c] is the value of hex digit c, or -1.
inline constexpr std::array<std::int8_t, 256> kHexValue = [] {
    std::array<std::int8_t, 256> t{};
    for (auto& v : t) v = -1;
    for (int c = 0; c < 10; ++c) t['0' + c] = static_cast<std::int8_t>(c);
    for (int c = 0; c < 6; ++c) {
        t['a' + c] = static_cast<std::int8_t>(10 + c);
        t['A' + c] = static_cast<std::int8_t>(10 + c);
    }
    return t;
}();

inline int hex_value(char c) {
    return kHexValue[static_cast<unsigned char>(c)];
}
inline bool is_digit(char c) {
    return c >= '0' && c <= '9';
}
inline bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

// A cursor over one line: the readers walk it token by token.
struct Cursor {
    const char* begin;  // start of the line (for columns)
    const char* p;
    const char* end;

    explicit Cursor(std::string_view line)
        : begin(line.data()), p(line.data()), end(line.data() + line.size()) {}
    bool done() const { return p >= end; }
    int column() const { return static_cast<int>(p - begin) + 1; }
    void skip_spaces() {
        while (p < end && is_space(*p)) ++p;
    }
    // The next run of non-space characters (empty at the end of the line).
    std::string_view token() {
        skip_spaces();
        const char* start = p;
        while (p < end && !is_space(*p)) ++p;
        return {start, static_cast<std::size_t>(p - start)};
    }
    std::string_view peek_token() const {
        Cursor copy = *this;
        return copy.token();
    }
};

// Parses all of `s` as hex; false when empty, too long for 32 bits or not hex.
inline bool parse_hex_u32(std::string_view s, std::uint32_t& out) {
    if (s.empty() || s.size() > 8) return false;
    std::uint32_t v = 0;
    for (char c : s) {
        const int d = hex_value(c);
        if (d < 0) return false;
        v = v << 4 | static_cast<std::uint32_t>(d);
    }
    out = v;
    return true;
}

inline bool parse_dec_u64(std::string_view s, std::uint64_t& out) {
    if (s.empty() || s.size() > 19) return false;
    std::uint64_t v = 0;
    for (char c : s) {
        if (!is_digit(c)) return false;
        v = v * 10 + static_cast<std::uint64_t>(c - '0');
    }
    out = v;
    return true;
}

// "12.345678" or "12" as nanoseconds; digits past the ninth decimal are dropped
// (truncated, like every capture tool's microsecond field). False when malformed.
inline bool parse_seconds_ns(std::string_view s, std::int64_t& out) {
    bool negative = false;
    if (!s.empty() && s[0] == '-') {
        negative = true;
        s.remove_prefix(1);
    }
    const auto dot = s.find('.');
    std::uint64_t whole = 0;
    if (!parse_dec_u64(s.substr(0, dot), whole) || whole > 9'000'000'000ull) return false;
    std::int64_t frac = 0;
    if (dot != std::string_view::npos) {
        const std::string_view f = s.substr(dot + 1);
        if (f.empty()) return false;
        std::int64_t scale = 100'000'000;
        for (char c : f) {
            if (!is_digit(c)) return false;
            frac += (c - '0') * scale;
            scale /= 10;
        }
    }
    const std::int64_t ns = static_cast<std::int64_t>(whole) * 1'000'000'000 + frac;
    out = negative ? -ns : ns;
    return true;
}

// CAN FD DLC code (0..15) to payload length (ISO 11898-1:2015, table 5).
inline constexpr std::array<std::uint8_t, 16> kDlcToLength{0, 1,  2,  3,  4,  5,  6,  7,
                                                           8, 12, 16, 20, 24, 32, 48, 64};

}  // namespace fovea::adapters::can::detail
