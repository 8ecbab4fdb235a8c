#pragma once
// The DBC tokenizer: identifiers, numbers, strings (multi-line, \" and \\ escapes)
// and punctuation, each with its 1-based line and column. Hand-written, no regex.
// A sign is part of a number only where a value can start ("[-3.4E+038|", "(1,-0.5)",
// "VAL_ 1 S -1 ..."), never after an alphanumeric ("@1-", "SG_MUL_VAL_ ... 2-5").

#include <cstdint>
#include <string>
#include <string_view>

namespace fovea::adapters::can::detail {

struct DbcToken {
    enum class Kind : std::uint8_t { End, Identifier, Number, String, Punct, Invalid };
    Kind kind = Kind::End;
    std::string_view text;  // strings: between the quotes, escapes not yet undone
    int line = 0;
    int column = 0;
    bool first_on_line = false;

    bool is(std::string_view s) const {
        return (kind == Kind::Identifier || kind == Kind::Punct) && text == s;
    }
    bool punct(char c) const { return kind == Kind::Punct && text.size() == 1 && text[0] == c; }
};

class DbcLexer {
  public:
    explicit DbcLexer(std::string_view text);
    const DbcToken& peek() const { return current_; }
    DbcToken next();
    // A string token's text with escapes undone and converted to UTF-8 (cp1252 input).
    static std::string string_value(const DbcToken& t);
    // Set when a string ran to the end of the file.
    bool unterminated_string() const { return unterminated_; }

  private:
    DbcToken scan();
    std::string_view text_;
    std::size_t pos_ = 0;
    int line_ = 1;
    std::size_t line_start_ = 0;
    int last_line_ = 0;  // line of the previous token, for first_on_line
    bool unterminated_ = false;
    DbcToken current_;
};

// `s` as UTF-8: unchanged when it is valid UTF-8, else read as Windows-1252.
std::string to_utf8(std::string_view s);

}  // namespace fovea::adapters::can::detail
