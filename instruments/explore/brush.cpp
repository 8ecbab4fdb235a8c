#include "instruments/explore/brush.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>

#include <fmt/format.h>

namespace fovea::instruments::explore {

std::string ExprError::str() const {
    return fmt::format("expr:{}: error: {}", column, message);
}

namespace {

using Kind = BrushNode::Kind;

struct Token {
    enum class Type { Name, Number, Open, Close, Comma, End } type = Type::End;
    std::string text;  // a name without its quotes, or a number as written
    double number = 0.0;
    int column = 1;
    bool quoted = false;
};

std::string describe(const Token& t) {
    switch (t.type) {
        case Token::Type::Name:
            return t.quoted ? fmt::format("\"{}\"", t.text) : fmt::format("'{}'", t.text);
        case Token::Type::Number:
            return fmt::format("the number {}", t.text);
        case Token::Type::Open:
            return "'('";
        case Token::Type::Close:
            return "')'";
        case Token::Type::Comma:
            return "','";
        case Token::Type::End:
            return "the end of the expression";
    }
    return "?";
}

bool name_start(char c) {
    return std::isalpha(static_cast<unsigned char>(c)) || c == '_';
}
bool name_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
}
bool number_start(std::string_view s, std::size_t i) {
    const char c = s[i];
    if (std::isdigit(static_cast<unsigned char>(c))) return true;
    if (c == '.' || c == '+' || c == '-')
        return i + 1 < s.size() && (std::isdigit(static_cast<unsigned char>(s[i + 1])) ||
                                    (s[i + 1] == '.' && c != '.' && i + 2 < s.size() &&
                                     std::isdigit(static_cast<unsigned char>(s[i + 2]))));
    return false;
}

class Parser {
  public:
    explicit Parser(std::string_view text) : s_(text) {}

    models::Expected<BrushNode, ExprError> parse() {
        next();
        if (failed_) return models::unexpected(error_);
        if (tok_.type == Token::Type::End) return fail(tok_.column, "the expression is empty");
        auto node = call();
        if (!node) return models::unexpected(error_);
        if (tok_.type != Token::Type::End)
            return fail(tok_.column,
                        fmt::format("unexpected {} after the expression", describe(tok_)));
        return std::move(*node);
    }

  private:
    models::Unexpected<ExprError> fail(int column, std::string message) {
        if (!failed_) error_ = {column, std::move(message)};
        failed_ = true;
        return models::unexpected(error_);
    }

    // The next character that is not white space after the current token ('\0': none).
    char next_char() const {
        for (std::size_t i = pos_; i < s_.size(); ++i)
            if (!std::isspace(static_cast<unsigned char>(s_[i]))) return s_[i];
        return '\0';
    }

    // Reads the next token into tok_.
    void next() {
        while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
        tok_ = Token{.column = static_cast<int>(pos_) + 1};
        if (pos_ >= s_.size()) return;
        const char c = s_[pos_];
        if (c == '(' || c == ')' || c == ',') {
            tok_.type = c == '('   ? Token::Type::Open
                        : c == ')' ? Token::Type::Close
                                   : Token::Type::Comma;
            ++pos_;
            return;
        }
        if (c == '"') return quoted_name();
        if (number_start(s_, pos_)) return number();
        if (name_start(c)) {
            const std::size_t begin = pos_;
            while (pos_ < s_.size() && name_char(s_[pos_])) ++pos_;
            tok_.type = Token::Type::Name;
            tok_.text = std::string(s_.substr(begin, pos_ - begin));
            return;
        }
        fail(tok_.column, fmt::format("unexpected character '{}'", c));
    }

    void quoted_name() {
        tok_.type = Token::Type::Name;
        tok_.quoted = true;
        for (++pos_; pos_ < s_.size(); ++pos_) {
            char c = s_[pos_];
            if (c == '"') {
                ++pos_;
                if (tok_.text.empty()) fail(tok_.column, "a signal name cannot be empty");
                return;
            }
            if (c == '\\' && pos_ + 1 < s_.size() && (s_[pos_ + 1] == '"' || s_[pos_ + 1] == '\\'))
                c = s_[++pos_];
            tok_.text += c;
        }
        fail(tok_.column, "the quoted name is not closed (a '\"' is missing)");
    }

    void number() {
        const std::size_t begin = pos_;
        if (s_[pos_] == '+' || s_[pos_] == '-') ++pos_;
        while (pos_ < s_.size() &&
               (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '.' ||
                ((s_[pos_] == '+' || s_[pos_] == '-') &&
                 (s_[pos_ - 1] == 'e' || s_[pos_ - 1] == 'E'))))
            ++pos_;
        tok_.type = Token::Type::Number;
        tok_.text = std::string(s_.substr(begin, pos_ - begin));
        // from_chars takes no leading '+'.
        const char* first = tok_.text.data() + (tok_.text[0] == '+' ? 1 : 0);
        const char* last = tok_.text.data() + tok_.text.size();
        const auto [end, ec] = std::from_chars(first, last, tok_.number);
        if (ec != std::errc() || end != last || !std::isfinite(tok_.number))
            fail(tok_.column, fmt::format("'{}' is not a number", tok_.text));
    }

    bool expect(Token::Type type, const char* what) {
        if (failed_) return false;
        if (tok_.type != type) {
            fail(tok_.column, fmt::format("expected {}, found {}", what, describe(tok_)));
            return false;
        }
        next();
        return !failed_;
    }

    std::optional<double> number_argument(const char* what) {
        if (failed_) return std::nullopt;
        if (tok_.type != Token::Type::Number) {
            fail(tok_.column,
                 fmt::format("expected a number ({}), found {}", what, describe(tok_)));
            return std::nullopt;
        }
        const double v = tok_.number;
        next();
        return v;
    }

    bool signal_argument(BrushNode& node) {
        if (failed_) return false;
        if (tok_.type != Token::Type::Name) {
            fail(tok_.column, fmt::format("expected a signal name, found {}", describe(tok_)));
            return false;
        }
        if (!tok_.quoted && next_char() == '(') {
            fail(tok_.column,
                 fmt::format("expected a signal name, found a call of '{}'", tok_.text));
            return false;
        }
        node.signal_names.push_back(tok_.text);
        node.signal_columns.push_back(tok_.column);
        next();
        return !failed_;
    }

    // ',' between arguments, or ')' after the last: says how many were wanted.
    bool separator(bool more, const std::string& function, const char* arity) {
        if (failed_) return false;
        if (more) {
            if (tok_.type == Token::Type::Comma) {
                next();
                return !failed_;
            }
            if (tok_.type == Token::Type::Close) {
                fail(tok_.column, fmt::format("{}() takes {}: too few arguments", function, arity));
                return false;
            }
            return expect(Token::Type::Comma, "','");
        }
        if (tok_.type == Token::Type::Comma) {
            fail(tok_.column, fmt::format("{}() takes {}: too many arguments", function, arity));
            return false;
        }
        return expect(Token::Type::Close, "')'");
    }

    std::optional<BrushNode> call() {
        if (tok_.type != Token::Type::Name || tok_.quoted) {
            fail(tok_.column, fmt::format("expected a brush (range, angle, and, or, not), found {}",
                                          describe(tok_)));
            return std::nullopt;
        }
        const Token function = tok_;
        BrushNode node;
        if (function.text == "range")
            node.kind = Kind::Range;
        else if (function.text == "angle")
            node.kind = Kind::Angle;
        else if (function.text == "and")
            node.kind = Kind::And;
        else if (function.text == "or")
            node.kind = Kind::Or;
        else if (function.text == "not")
            node.kind = Kind::Not;
        else {
            fail(function.column, fmt::format("unknown brush '{}' (expected range, angle, and, "
                                              "or, not)",
                                              function.text));
            return std::nullopt;
        }
        next();
        if (!expect(Token::Type::Open, fmt::format("'(' after '{}'", function.text).c_str()))
            return std::nullopt;
        switch (node.kind) {
            case Kind::Range:
                if (!range(node, function)) return std::nullopt;
                break;
            case Kind::Angle:
                if (!angle(node, function)) return std::nullopt;
                break;
            case Kind::And:
            case Kind::Or:
            case Kind::Not: {
                const bool unary = node.kind == Kind::Not;
                const char* arity = unary ? "one brush" : "two brushes";
                for (int i = 0; i < (unary ? 1 : 2); ++i) {
                    if (tok_.type == Token::Type::Close) {
                        fail(tok_.column,
                             fmt::format("{}() takes {}: too few arguments", function.text, arity));
                        return std::nullopt;
                    }
                    auto operand = call();
                    if (!operand) return std::nullopt;
                    node.operands.push_back(std::move(*operand));
                    if (!separator(i + 1 < (unary ? 1 : 2), function.text, arity))
                        return std::nullopt;
                }
                break;
            }
        }
        return node;
    }

    bool range(BrushNode& node, const Token& function) {
        const char* arity = "3 or 4 arguments (signal, low, high[, falloff])";
        if (!signal_argument(node) || !separator(true, "range", arity)) return false;
        const int lo_column = tok_.column;
        const auto lo = number_argument("low");
        if (!lo || !separator(true, "range", arity)) return false;
        const auto hi = number_argument("high");
        if (!hi) return false;
        node.lo = *lo;
        node.hi = *hi;
        if (tok_.type == Token::Type::Comma) {
            next();
            const int f_column = tok_.column;
            const auto f = number_argument("falloff");
            if (!f) return false;
            if (*f < 0.0) {
                fail(f_column, fmt::format("the falloff of range() must not be negative ({})", *f));
                return false;
            }
            node.falloff = *f;
            if (tok_.type == Token::Type::Comma) {
                fail(tok_.column, fmt::format("range() takes {}: too many arguments", arity));
                return false;
            }
        }
        if (!expect(Token::Type::Close, "')'")) return false;
        if (node.lo > node.hi) {
            fail(lo_column, fmt::format("range() low ({}) is above high ({})", node.lo, node.hi));
            return false;
        }
        (void)function;
        return true;
    }

    bool angle(BrushNode& node, const Token& function) {
        const char* arity = "4 arguments (signal A, signal B, degrees low, degrees high)";
        if (!signal_argument(node) || !separator(true, "angle", arity)) return false;
        if (!signal_argument(node) || !separator(true, "angle", arity)) return false;
        const int lo_column = tok_.column;
        const auto lo = number_argument("degrees low");
        if (!lo || !separator(true, "angle", arity)) return false;
        const auto hi = number_argument("degrees high");
        if (!hi || !separator(false, "angle", arity)) return false;
        node.lo = *lo;
        node.hi = *hi;
        if (node.lo > node.hi) {
            fail(lo_column,
                 fmt::format("angle() low ({} deg) is above high ({} deg)", node.lo, node.hi));
            return false;
        }
        (void)function;
        return true;
    }

    std::string_view s_;
    std::size_t pos_ = 0;
    Token tok_;
    bool failed_ = false;
    ExprError error_;
};

bool plain_name(const std::string& name) {
    if (name.empty() || !name_start(name[0])) return false;
    for (char c : name)
        if (!name_char(c)) return false;
    return name != "range" && name != "angle" && name != "and" && name != "or" && name != "not";
}

std::string format_name(const std::string& name) {
    if (plain_name(name)) return name;
    std::string out = "\"";
    for (char c : name) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + "\"";
}

void collect_signals(const BrushNode& node, std::vector<std::string>& out) {
    for (const auto& s : node.signal_names)
        if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
    for (const auto& o : node.operands) collect_signals(o, out);
}

}  // namespace

models::Expected<BrushNode, ExprError> parse_brush(std::string_view text) {
    return Parser(text).parse();
}

std::string format_brush(const BrushNode& node) {
    switch (node.kind) {
        case Kind::Range:
            if (node.falloff > 0.0)
                return fmt::format("range({}, {}, {}, {})", format_name(node.signal_names[0]),
                                   node.lo, node.hi, node.falloff);
            return fmt::format("range({}, {}, {})", format_name(node.signal_names[0]), node.lo,
                               node.hi);
        case Kind::Angle:
            return fmt::format("angle({}, {}, {}, {})", format_name(node.signal_names[0]),
                               format_name(node.signal_names[1]), node.lo, node.hi);
        case Kind::And:
            return fmt::format("and({}, {})", format_brush(node.operands[0]),
                               format_brush(node.operands[1]));
        case Kind::Or:
            return fmt::format("or({}, {})", format_brush(node.operands[0]),
                               format_brush(node.operands[1]));
        case Kind::Not:
            return fmt::format("not({})", format_brush(node.operands[0]));
    }
    return {};
}

std::vector<std::string> brush_signals(const BrushNode& node) {
    std::vector<std::string> out;
    collect_signals(node, out);
    return out;
}

std::string composite_name(BrushNode::Kind kind, const std::vector<std::string>& parts) {
    // A part that is itself made with a word gets parentheses, so the name reads as the
    // expression does.
    auto part = [](const std::string& p) {
        return p.find(' ') != std::string::npos ? "(" + p + ")" : p;
    };
    if (kind == Kind::Not && parts.size() == 1) return "not " + part(parts[0]);
    if ((kind == Kind::And || kind == Kind::Or) && parts.size() == 2)
        return part(parts[0]) + (kind == Kind::And ? " and " : " or ") + part(parts[1]);
    return parts.empty() ? std::string() : parts[0];
}

}  // namespace fovea::instruments::explore
