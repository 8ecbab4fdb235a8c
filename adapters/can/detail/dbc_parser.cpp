// DBC statements (Vector "DBC File Format Documentation" 1.0.5 section numbers in
// the comments), read into a Database. Resolution of what refers across statements is
// in dbc_resolve.cpp.

#include "adapters/can/detail/dbc_parser.h"

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <charconv>

namespace fovea::adapters::can::detail {

using Kind = DbcToken::Kind;

namespace {
constexpr std::array<std::string_view, 35> kKeywords{"VERSION",
                                                     "NS_",
                                                     "BS_",
                                                     "BU_",
                                                     "BO_",
                                                     "SG_",
                                                     "CM_",
                                                     "BA_DEF_",
                                                     "BA_DEF_DEF_",
                                                     "BA_",
                                                     "BA_DEF_REL_",
                                                     "BA_REL_",
                                                     "BA_DEF_DEF_REL_",
                                                     "VAL_",
                                                     "VAL_TABLE_",
                                                     "SIG_VALTYPE_",
                                                     "SG_MUL_VAL_",
                                                     "EV_",
                                                     "ENVVAR_DATA_",
                                                     "BO_TX_BU_",
                                                     "SIG_GROUP_",
                                                     "SGTYPE_",
                                                     "SGTYPE_VAL_",
                                                     "SIG_TYPE_REF_",
                                                     "CAT_DEF_",
                                                     "CAT_",
                                                     "FILTER",
                                                     "BA_SGTYPE_",
                                                     "BA_DEF_SGTYPE_",
                                                     "BU_SG_REL_",
                                                     "BU_EV_REL_",
                                                     "BU_BO_REL_",
                                                     "SIGTYPE_VALTYPE_",
                                                     "NS_DESC_",
                                                     "EV_DATA_"};

bool parse_double(std::string_view s, double& out) {
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc{} && end == s.data() + s.size();
}
}  // namespace

DbcParser::DbcParser(std::string_view text, const std::string& file,
                     models::Diagnostics& diagnostics)
    : lexer_(text), file_(file), diagnostics_(diagnostics) {
    db_.file = file;
}

void DbcParser::error(const Token& t, std::string message) {
    diagnostics_.error(file_, t.line, t.column, std::move(message));
}
void DbcParser::warning(const Token& t, std::string message) {
    diagnostics_.warning(file_, t.line, t.column, std::move(message));
}
void DbcParser::warning_at(int line, int column, std::string message) {
    diagnostics_.warning(file_, line, column, std::move(message));
}

bool DbcParser::is_keyword(const Token& t) const {
    return t.kind == Kind::Identifier &&
           std::find(kKeywords.begin(), kKeywords.end(), t.text) != kKeywords.end();
}

// Error recovery: up to and including the next ';', or to the next keyword that
// starts a line.
void DbcParser::skip_statement() {
    while (lexer_.peek().kind != Kind::End) {
        const Token& t = lexer_.peek();
        if (t.first_on_line && is_keyword(t)) return;
        if (lexer_.next().punct(';')) return;
    }
}

bool DbcParser::expect(char punct, const char* what) {
    if (lexer_.peek().punct(punct)) {
        lexer_.next();
        return true;
    }
    const Token& t = lexer_.peek();
    error(t,
          fmt::format("expected '{}' {}, found {}", punct, what,
                      t.kind == Kind::End ? "the end of the file" : fmt::format("'{}'", t.text)));
    return false;
}

std::optional<double> DbcParser::number(const char* what) {
    const Token& t = lexer_.peek();
    double v = 0;
    if (t.kind == Kind::Number && parse_double(t.text, v)) {
        lexer_.next();
        return v;
    }
    error(t, fmt::format("expected {} (a number), found '{}'", what, t.text));
    return std::nullopt;
}

std::optional<std::uint64_t> DbcParser::unsigned_number(const char* what) {
    const Token& t = lexer_.peek();
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
    if (t.kind == Kind::Number && ec == std::errc{} && end == t.text.data() + t.text.size()) {
        lexer_.next();
        return v;
    }
    error(t, fmt::format("expected {} (a whole number), found '{}'", what, t.text));
    return std::nullopt;
}

std::optional<std::int64_t> DbcParser::integer(const char* what) {
    const Token& t = lexer_.peek();
    std::string_view s = t.text;
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (t.kind == Kind::Number && ec == std::errc{} && end == s.data() + s.size()) {
        lexer_.next();
        return v;
    }
    // Raw values of 64-bit unsigned signals above INT64_MAX: keep the bit pattern.
    std::uint64_t u = 0;
    const auto [uend, uec] = std::from_chars(s.data(), s.data() + s.size(), u);
    if (t.kind == Kind::Number && uec == std::errc{} && uend == s.data() + s.size()) {
        lexer_.next();
        return static_cast<std::int64_t>(u);
    }
    error(t, fmt::format("expected {} (an integer), found '{}'", what, t.text));
    return std::nullopt;
}

std::optional<std::string> DbcParser::identifier(const char* what) {
    const Token& t = lexer_.peek();
    if (t.kind == Kind::Identifier) return std::string(lexer_.next().text);
    error(t, fmt::format("expected {} (a name), found '{}'", what, t.text));
    return std::nullopt;
}

std::optional<std::string> DbcParser::string(const char* what) {
    const Token& t = lexer_.peek();
    if (t.kind == Kind::String) return DbcLexer::string_value(lexer_.next());
    error(t, fmt::format("expected {} (a quoted string), found '{}'", what, t.text));
    return std::nullopt;
}

std::optional<DbcAttributeValue> DbcParser::attribute_literal() {
    const Token& t = lexer_.peek();
    DbcAttributeValue v;
    if (t.kind == Kind::String) {
        v.text = DbcLexer::string_value(lexer_.next());
        return v;
    }
    if (auto n = number("the attribute value")) {
        v.number = *n;
        return v;
    }
    return std::nullopt;
}

bool DbcParser::end_statement() {
    if (lexer_.peek().punct(';')) {
        lexer_.next();
        return true;
    }
    warning(lexer_.peek(), "missing ';' at the end of the statement");
    skip_statement();
    return false;
}

int DbcParser::message_by_raw_id(const Token& at, std::uint64_t raw, bool warn) {
    const auto it =
        raw <= 0xFFFFFFFFu ? by_raw_id_.find(static_cast<std::uint32_t>(raw)) : by_raw_id_.end();
    if (it != by_raw_id_.end()) return it->second;
    if (warn && raw != independent_raw_id_)
        warning(at, fmt::format("no message with ID {} (BO_ {}) in this file", raw, raw));
    return -1;
}

int DbcParser::signal_index(const DbcMessage& m, std::string_view name) const {
    for (std::size_t i = 0; i < m.signals.size(); ++i)
        if (m.signals[i].name == name) return static_cast<int>(i);
    return -1;
}

Database DbcParser::run() {
    while (lexer_.peek().kind != Kind::End) {
        const Token t = lexer_.next();
        if (t.kind == Kind::Identifier) {
            statement(t);
        } else if (!t.punct(';')) {
            error(t, fmt::format("expected a keyword (BO_, SG_, CM_, ...), found '{}'", t.text));
            skip_statement();
        }
    }
    if (lexer_.unterminated_string())
        error(lexer_.peek(), "a string is not closed before the end of the file");
    finish();
    return std::move(db_);
}

void DbcParser::statement(const Token& k) {
    if (k.text == "VERSION") {
        if (auto v = string("the version")) db_.version = *v;
    } else if (k.text == "NS_") {  // 8: new symbols, one per line
        if (lexer_.peek().punct(':')) lexer_.next();
        while (lexer_.peek().kind != Kind::End &&
               !(lexer_.peek().first_on_line && lexer_.peek().column == 1) &&
               !lexer_.peek().is("BS_"))
            lexer_.next();
    } else if (k.text == "BS_") {  // 7: bit timing, obsolete
        if (lexer_.peek().punct(':')) lexer_.next();
        while (lexer_.peek().kind != Kind::End && !lexer_.peek().first_on_line) lexer_.next();
    } else if (k.text == "BU_") {  // 8: nodes
        if (expect(':', "after BU_"))
            while (lexer_.peek().kind == Kind::Identifier && !is_keyword(lexer_.peek()))
                db_.nodes.emplace_back(lexer_.next().text);
    } else if (k.text == "BO_") {
        message(k);
    } else if (k.text == "SG_") {
        signal(k);
    } else if (k.text == "CM_") {
        comment();
    } else if (k.text == "BA_DEF_" || k.text == "BA_DEF_REL_") {
        attribute_definition(k.text == "BA_DEF_REL_");
    } else if (k.text == "BA_DEF_DEF_") {
        attribute_default();
    } else if (k.text == "BA_") {
        attribute_value();
    } else if (k.text == "VAL_TABLE_") {
        value_table();
    } else if (k.text == "VAL_") {
        value_labels(k);
    } else if (k.text == "SIG_VALTYPE_") {
        signal_value_type();
    } else if (k.text == "SG_MUL_VAL_") {
        extended_multiplexing(k);
    } else if (k.text == "BO_TX_BU_") {
        message_senders();
    } else if (k.text == "SIG_GROUP_") {
        signal_group();
    } else if (k.text == "EV_") {
        environment_variable();
    } else if (is_keyword(k)) {
        skip_statement();  // accepted, not used: relations, signal types, categories, filters
    } else {
        warning(k, fmt::format("unknown keyword '{}'; the statement is skipped", k.text));
        skip_statement();
    }
}

// 8.1: BO_ <id> <name>: <size> <transmitter>
void DbcParser::message(const Token& k) {
    current_message_ = -1;
    skipping_message_ = true;
    const Token id_token = lexer_.peek();
    const auto raw = unsigned_number("the message ID");
    if (!raw) return skip_statement();
    const Token name_token = lexer_.peek();
    const auto name = identifier("the message name");
    if (!name || !expect(':', "after the message name")) return skip_statement();
    const Token size_token = lexer_.peek();
    const auto size = unsigned_number("the message size in bytes");
    if (!size) return skip_statement();
    std::string transmitter;
    if (lexer_.peek().kind == Kind::Identifier && !lexer_.peek().first_on_line)
        transmitter = lexer_.next().text;
    if (*name == "VECTOR__INDEPENDENT_SIG_MSG") {  // holds signals that are on no message
        independent_raw_id_ = *raw;
        return;
    }
    if (*raw > 0xFFFFFFFFu)
        return error(id_token, fmt::format("message ID {} does not fit in 32 bits", *raw));
    const bool extended = *raw & 0x80000000u;
    const auto id = static_cast<std::uint32_t>(*raw & 0x7FFFFFFFu);
    // An ID too long for its format cannot match any frame: the message is left out.
    if (extended && id > 0x1FFFFFFF)
        return warning(id_token,
                       fmt::format("extended message ID 0x{:X} of '{}' is longer than 29 bits; the "
                                   "message is left out",
                                   id, *name));
    if (!extended && id > 0x7FF)
        return warning(
            id_token,
            fmt::format("standard message ID 0x{:X} of '{}' is longer than 11 bits (an "
                        "extended ID is written with 0x80000000 added: {}); the message is "
                        "left out",
                        id, *name, static_cast<std::uint64_t>(id) | 0x80000000u));
    if (auto it = by_raw_id_.find(static_cast<std::uint32_t>(*raw)); it != by_raw_id_.end()) {
        const auto& first = db_.messages[static_cast<std::size_t>(it->second)];
        return warning(
            id_token, fmt::format("message '{}' has the ID of '{}' (line {}); it is ignored", *name,
                                  first.name, first.line));
    }
    static constexpr std::array<std::uint32_t, 16> kLegal{0, 1,  2,  3,  4,  5,  6,  7,
                                                          8, 12, 16, 20, 24, 32, 48, 64};
    std::uint32_t bytes = static_cast<std::uint32_t>(std::min<std::uint64_t>(*size, 64));
    if (std::find(kLegal.begin(), kLegal.end(), *size) == kLegal.end())
        warning(size_token,
                fmt::format("message '{}' has size {}, which is not a CAN or CAN FD length "
                            "(0..8, 12, 16, 20, 24, 32, 48, 64)",
                            *name, *size));
    DbcMessage m;
    m.id = id;
    m.extended = extended;
    m.name = *name;
    m.size = bytes;
    m.transmitter = transmitter;
    m.line = k.line;
    m.column = k.column;
    (void)name_token;
    by_raw_id_[static_cast<std::uint32_t>(*raw)] = static_cast<int>(db_.messages.size());
    current_message_ = static_cast<int>(db_.messages.size());
    skipping_message_ = false;
    db_.messages.push_back(std::move(m));
    extra_.emplace_back();
}

// 8.2: SG_ <name> [M|mN|mNM] : <start>|<length>@<order><sign> (<factor>,<offset>)
//      [<min>|<max>] "<unit>" <receiver>{,<receiver>}
void DbcParser::signal(const Token& k) {
    if (current_message_ < 0) {
        if (!skipping_message_) error(k, "SG_ outside a message (no BO_ before it)");
        return skip_statement();
    }
    DbcSignal s;
    s.line = k.line;
    s.column = k.column;
    const auto name = identifier("the signal name");
    if (!name) return skip_statement();
    s.name = *name;
    int mux_value = -1;
    if (lexer_.peek().kind == Kind::Identifier) {
        const Token mux = lexer_.next();
        std::string_view m = mux.text;
        bool ok = false;
        if (m == "M") {
            s.multiplexor = ok = true;
        } else if (m.size() >= 2 && m[0] == 'm') {
            std::string_view digits = m.substr(1);
            if (digits.back() == 'M') s.multiplexor = true, digits.remove_suffix(1);
            unsigned v = 0;
            const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
            ok = ec == std::errc{} && end == digits.data() + digits.size() && !digits.empty() &&
                 v <= 0x7FFFFFFF;
            mux_value = static_cast<int>(v);
        }
        if (m == "m") {
            warning(
                mux,
                fmt::format(
                    "signal '{}' has the multiplexer indicator 'm' without a value; it is decoded "
                    "as always present",
                    s.name));
        } else if (!ok) {
            error(mux, fmt::format("'{}' is not a multiplexer indicator (M, m<N> or m<N>M)", m));
            return skip_statement();
        }
    }
    if (!expect(':', "after the signal name")) return skip_statement();
    const Token start_token = lexer_.peek();
    const auto start = unsigned_number("the start bit");
    if (!start || !expect('|', "after the start bit")) return skip_statement();
    const Token length_token = lexer_.peek();
    const auto length = unsigned_number("the signal length");
    if (!length || !expect('@', "after the signal length")) return skip_statement();
    const Token order = lexer_.next();
    if (order.kind != Kind::Number || (order.text != "0" && order.text != "1")) {
        error(order, "the byte order must be 1 (Intel, little endian) or 0 (Motorola, big endian)");
        return skip_statement();
    }
    const Token sign = lexer_.next();
    if (!sign.punct('+') && !sign.punct('-')) {
        error(sign, "expected '+' (unsigned) or '-' (signed) after the byte order");
        return skip_statement();
    }
    if (!expect('(', "before the factor")) return skip_statement();
    const auto factor = number("the factor");
    if (!factor || !expect(',', "between factor and offset")) return skip_statement();
    const auto offset = number("the offset");
    if (!offset || !expect(')', "after the offset") || !expect('[', "before the minimum"))
        return skip_statement();
    const auto min = number("the minimum");
    if (!min || !expect('|', "between minimum and maximum")) return skip_statement();
    const auto max = number("the maximum");
    if (!max || !expect(']', "after the maximum")) return skip_statement();
    const auto unit = string("the unit");
    if (!unit) return skip_statement();
    // Receivers: names on the same line, or continued after a comma.
    bool after_comma = false;
    while (lexer_.peek().kind == Kind::Identifier && !is_keyword(lexer_.peek()) &&
           (after_comma || !lexer_.peek().first_on_line)) {
        s.receivers.emplace_back(lexer_.next().text);
        after_comma = lexer_.peek().punct(',');
        if (after_comma) lexer_.next();
    }
    if (*length < 1 || *length > 64) {
        error(length_token,
              fmt::format("signal '{}' is {} bits long; Fovea decodes 1 to 64", s.name, *length));
        return;
    }
    if (*start >= 512) {
        error(start_token,
              fmt::format("signal '{}' starts at bit {}, beyond the 64 bytes of a CAN FD frame",
                          s.name, *start));
        return;
    }
    s.start_bit = static_cast<std::uint32_t>(*start);
    s.length = static_cast<std::uint32_t>(*length);
    s.order = order.text == "1" ? ByteOrder::LittleEndian : ByteOrder::BigEndian;
    if (!for_each_bit(s, [](int pos) { return pos < 512; })) {
        error(start_token,
              fmt::format("signal '{}' runs past the 64 bytes of a CAN FD frame", s.name));
        return;
    }
    s.is_signed = sign.punct('-');
    s.factor = *factor;
    s.offset = *offset;
    s.min = *min;
    s.max = *max;
    s.unit = *unit;
    auto& m = db_.messages[static_cast<std::size_t>(current_message_)];
    if (signal_index(m, s.name) >= 0) {
        error(k, fmt::format("message '{}' already has a signal '{}'; this one is ignored", m.name,
                             s.name));
        return;
    }
    m.signals.push_back(std::move(s));
    extra_[static_cast<std::size_t>(current_message_)].mux_value.push_back(mux_value);
}

// 13: CM_ [BU_ <node> | BO_ <id> | SG_ <id> <signal> | EV_ <name>] "<text>";
void DbcParser::comment() {
    const Token object = lexer_.peek();
    DbcMessage* m = nullptr;
    std::string* target = nullptr;
    std::string sink;
    if (object.is("BO_") || object.is("SG_")) {
        lexer_.next();
        const Token at = lexer_.peek();
        const auto raw = unsigned_number("the message ID");
        if (!raw) return skip_statement();
        const int index = message_by_raw_id(at, *raw, true);
        if (index >= 0) m = &db_.messages[static_cast<std::size_t>(index)];
        if (object.is("SG_") && lexer_.peek().kind == Kind::String) {
            warning(lexer_.peek(),
                    "CM_ SG_ without a signal name; the comment is kept for the message");
            if (m) target = &m->comment;
        } else if (object.is("SG_")) {
            const Token sig_at = lexer_.peek();
            const auto name = identifier("the signal name");
            if (!name) return skip_statement();
            const int si = m ? signal_index(*m, *name) : -1;
            if (m && si < 0)
                warning(sig_at, fmt::format("message '{}' has no signal '{}'", m->name, *name));
            if (si >= 0) target = &m->signals[static_cast<std::size_t>(si)].comment;
        } else if (m) {
            target = &m->comment;
        }
    } else if (object.is("BU_") || object.is("EV_")) {
        lexer_.next();
        if (!identifier("the name")) return skip_statement();
    }
    const auto text = string("the comment text");
    if (!text) return skip_statement();
    (target ? *target : sink) = *text;
    end_statement();
}

}  // namespace fovea::adapters::can::detail
