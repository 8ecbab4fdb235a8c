#include "adapters/can/detail/dbc_lexer.h"

#include <array>
#include <charconv>

namespace fovea::adapters::can::detail {

namespace {
bool ident_start(unsigned char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
}
bool ident_char(unsigned char c) {
    return ident_start(c) || (c >= '0' && c <= '9');
}
bool digit(unsigned char c) {
    return c >= '0' && c <= '9';
}

bool valid_utf8(std::string_view s) {
    std::size_t i = 0;
    while (i < s.size()) {
        const auto c = static_cast<unsigned char>(s[i]);
        const int n = c < 0x80         ? 0
                      : (c >> 5) == 6  ? 1
                      : (c >> 4) == 14 ? 2
                      : (c >> 3) == 30 ? 3
                                       : -1;
        if (n < 0 || i + static_cast<std::size_t>(n) >= s.size()) return false;
        for (int k = 1; k <= n; ++k)
            if ((static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]) >> 6) != 2)
                return false;
        i += static_cast<std::size_t>(n) + 1;
    }
    return true;
}

// Windows-1252 0x80..0x9F (the rest of the upper half is Latin-1).
constexpr std::array<char16_t, 32> kCp1252High{
    0x20AC, 0xFFFD, 0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021, 0x02C6, 0x2030, 0x0160,
    0x2039, 0x0152, 0xFFFD, 0x017D, 0xFFFD, 0xFFFD, 0x2018, 0x2019, 0x201C, 0x201D, 0x2022,
    0x2013, 0x2014, 0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0xFFFD, 0x017E, 0x0178};

void put_utf8(std::string& out, char32_t cp) {
    if (cp < 0x80) {
        out += static_cast<char>(cp);
    } else if (cp < 0x800) {
        out += static_cast<char>(0xC0 | (cp >> 6));
        out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
        out += static_cast<char>(0xE0 | (cp >> 12));
        out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (cp & 0x3F));
    }
}
}  // namespace

std::string to_utf8(std::string_view s) {
    if (valid_utf8(s)) return std::string(s);
    std::string out;
    out.reserve(s.size() + s.size() / 4);
    for (char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        put_utf8(out, c >= 0x80 && c < 0xA0 ? kCp1252High[c - 0x80] : c);
    }
    return out;
}

DbcLexer::DbcLexer(std::string_view text) : text_(text) {
    if (text_.starts_with("\xEF\xBB\xBF")) pos_ = line_start_ = 3;  // UTF-8 byte order mark
    current_ = scan();
}

DbcToken DbcLexer::next() {
    DbcToken t = current_;
    current_ = scan();
    return t;
}

DbcToken DbcLexer::scan() {
    // Skip white space and "//" comments (some generators write them).
    for (;;) {
        while (pos_ < text_.size()) {
            const char c = text_[pos_];
            if (c == '\n') {
                ++line_;
                line_start_ = ++pos_;
            } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
                ++pos_;
            } else {
                break;
            }
        }
        if (pos_ + 1 < text_.size() && text_[pos_] == '/' && text_[pos_ + 1] == '/') {
            while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
            continue;
        }
        break;
    }
    DbcToken t;
    t.line = line_;
    t.column = static_cast<int>(pos_ - line_start_) + 1;
    t.first_on_line = line_ != last_line_;
    last_line_ = line_;
    if (pos_ >= text_.size()) return t;
    const std::size_t start = pos_;
    const auto c = static_cast<unsigned char>(text_[pos_]);
    const auto at = [&](std::size_t i) {
        return i < text_.size() ? static_cast<unsigned char>(text_[i]) : 0;
    };
    const bool after_word = start > 0 && (ident_char(at(start - 1)) || at(start - 1) == '.');
    if (ident_start(c)) {
        while (pos_ < text_.size() && ident_char(at(pos_))) ++pos_;
        t.kind = DbcToken::Kind::Identifier;
    } else if (digit(c) ||
               ((c == '-' || c == '+') && !after_word &&
                (digit(at(pos_ + 1)) || at(pos_ + 1) == '.')) ||
               (c == '.' && digit(at(pos_ + 1)))) {
        ++pos_;
        while (pos_ < text_.size()) {
            const auto d = at(pos_);
            if (digit(d) || d == '.' || ident_char(d)) {  // digits, 0x.., exponents
                ++pos_;
            } else if ((d == '+' || d == '-') && (at(pos_ - 1) == 'e' || at(pos_ - 1) == 'E')) {
                ++pos_;
            } else {
                break;
            }
        }
        t.kind = DbcToken::Kind::Number;
        // Names may start with a digit ("64_BIT_LE", "0_COUNTER"): a word that is no number.
        const std::string_view word = text_.substr(start, pos_ - start);
        double ignored = 0;
        const char* first = word.data() + (word[0] == '+' ? 1 : 0);
        const auto [end, ec] = std::from_chars(first, word.data() + word.size(), ignored);
        if ((ec != std::errc{} || end != word.data() + word.size()) && digit(c) &&
            word.find('.') == std::string_view::npos)
            t.kind = DbcToken::Kind::Identifier;
    } else if (c == '"') {
        ++pos_;
        const std::size_t body = pos_;
        while (pos_ < text_.size() && text_[pos_] != '"') {
            if (text_[pos_] == '\\' && pos_ + 1 < text_.size()) ++pos_;
            if (text_[pos_] == '\n') {
                ++line_;
                line_start_ = pos_ + 1;
            }
            ++pos_;
        }
        t.kind = DbcToken::Kind::String;
        t.text = text_.substr(body, pos_ - body);
        if (pos_ >= text_.size())
            unterminated_ = true;
        else
            ++pos_;
        last_line_ = line_;
        return t;
    } else {
        ++pos_;
        t.kind = (c < 0x80 && c > ' ') ? DbcToken::Kind::Punct : DbcToken::Kind::Invalid;
    }
    t.text = text_.substr(start, pos_ - start);
    return t;
}

std::string DbcLexer::string_value(const DbcToken& t) {
    std::string raw;
    raw.reserve(t.text.size());
    for (std::size_t i = 0; i < t.text.size(); ++i) {
        if (t.text[i] == '\\' && i + 1 < t.text.size() &&
            (t.text[i + 1] == '"' || t.text[i + 1] == '\\'))
            ++i;
        raw += t.text[i];
    }
    return to_utf8(raw);
}

}  // namespace fovea::adapters::can::detail
