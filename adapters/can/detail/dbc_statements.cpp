// DBC statements about what messages and signals were declared with: attribute
// definitions, defaults and values, value tables and labels, value types, extended
// multiplexing, senders, signal groups and environment variables (Vector "DBC File
// Format Documentation" 1.0.5 section numbers in the comments). Messages, signals,
// comments and the token readers are in dbc_parser.cpp.

#include <algorithm>

#include <fmt/format.h>

#include "adapters/can/detail/dbc_parser.h"

namespace fovea::adapters::can::detail {

using Kind = DbcToken::Kind;

// 12.1: BA_DEF_ [BU_|BO_|SG_|EV_] "<name>" INT|HEX|FLOAT <min> <max> | STRING | ENUM "<v>",...;
void DbcParser::attribute_definition(bool relation) {
    AttributeDef def;
    const Token object = lexer_.peek();
    if (object.kind == Kind::Identifier) def.object = lexer_.next().text;
    const auto name = string("the attribute name");
    if (!name) return skip_statement();
    const auto type = identifier("the attribute type (INT, HEX, FLOAT, STRING or ENUM)");
    if (!type) return skip_statement();
    def.type = *type;
    if (def.type == "ENUM") {
        while (lexer_.peek().kind == Kind::String) {
            def.enum_values.push_back(DbcLexer::string_value(lexer_.next()));
            if (lexer_.peek().punct(',')) lexer_.next();
        }
    } else if (def.type == "INT" || def.type == "HEX" || def.type == "FLOAT") {
        if (!number("the minimum") || !number("the maximum")) return skip_statement();
    } else if (def.type != "STRING") {
        error(object, fmt::format("unknown attribute type '{}'", def.type));
        return skip_statement();
    }
    if (!relation) attribute_defs_[*name] = std::move(def);
    end_statement();
}

// 12.1: BA_DEF_DEF_ "<name>" <value>;
void DbcParser::attribute_default() {
    const Token at = lexer_.peek();
    const auto name = string("the attribute name");
    if (!name) return skip_statement();
    auto value = attribute_literal();
    if (!value) return skip_statement();
    auto it = attribute_defs_.find(*name);
    if (it == attribute_defs_.end()) {
        warning(at, fmt::format("default for attribute '{}', which no BA_DEF_ defines", *name));
    } else {
        it->second.default_value = std::move(*value);
    }
    end_statement();
}

// 12.2: BA_ "<name>" [BU_ <node> | BO_ <id> | SG_ <id> <signal> | EV_ <name>] <value>;
void DbcParser::attribute_value() {
    const Token at = lexer_.peek();
    const auto name = string("the attribute name");
    if (!name) return skip_statement();
    const Token object = lexer_.peek();
    int message = -1;
    std::string signal_name, node_name;
    bool on_database = true;
    if (object.is("BO_") || object.is("SG_")) {
        on_database = false;
        lexer_.next();
        const Token id_at = lexer_.peek();
        const auto raw = unsigned_number("the message ID");
        if (!raw) return skip_statement();
        message = message_by_raw_id(id_at, *raw, false);
        if (object.is("SG_")) {
            auto s = identifier("the signal name");
            if (!s) return skip_statement();
            signal_name = *s;
        }
    } else if (object.is("BU_") || object.is("EV_")) {
        on_database = false;
        lexer_.next();
        auto n = identifier("the name");
        if (!n) return skip_statement();
        if (object.is("BU_")) node_name = *n;
    }
    auto value = attribute_literal();
    if (!value) return skip_statement();
    const auto def = attribute_defs_.find(*name);
    if (def == attribute_defs_.end()) {
        warning(at, fmt::format("attribute '{}' is not defined by a BA_DEF_", *name));
    } else if (def->second.type == "ENUM" && value->number) {
        // Compared as a double first: converting one beyond size_t (1e28) is undefined.
        const double n = *value->number;
        const auto& names = def->second.enum_values;
        if (n >= 0 && n < static_cast<double>(names.size()))
            value->text = names[static_cast<std::size_t>(n)];
    }
    if (on_database) {
        db_.attributes[*name] = std::move(*value);
    } else if (message >= 0 && signal_name.empty()) {
        extra_[static_cast<std::size_t>(message)].attributes[*name] = std::move(*value);
    } else if (message >= 0 && *name == "SystemSignalLongSymbol" && !value->text.empty()) {
        extra_[static_cast<std::size_t>(message)].signal_long_names[signal_name] = value->text;
    } else if (message >= 0) {
        extra_[static_cast<std::size_t>(message)].signal_attributes[signal_name][*name] =
            std::move(*value);
    } else if (!node_name.empty() && *name == "SystemNodeLongSymbol" && !value->text.empty()) {
        node_long_names_[node_name] = value->text;
    }
    end_statement();
}

// 11: VAL_TABLE_ <name> {<value> "<label>"};
void DbcParser::value_table() {
    const auto name = identifier("the value table name");
    if (!name) return skip_statement();
    std::vector<ValueLabel> labels;
    while (lexer_.peek().kind == Kind::Number) {
        const auto v = integer("the raw value");
        const auto label = string("the value's label");
        if (!v || !label) return skip_statement();
        labels.push_back({*v, *label});
    }
    std::sort(labels.begin(), labels.end(), [](auto& a, auto& b) { return a.value < b.value; });
    db_.value_tables[*name] = std::move(labels);
    end_statement();
}

// 11: VAL_ <id> <signal> {<value> "<label>"}; (or VAL_ <env var> ... for environment variables)
void DbcParser::value_labels(const Token& k) {
    (void)k;
    if (lexer_.peek().kind == Kind::Identifier) return skip_statement();  // environment variable
    const Token at = lexer_.peek();
    const auto raw = unsigned_number("the message ID");
    if (!raw) return skip_statement();
    const Token sig_at = lexer_.peek();
    const auto name = identifier("the signal name");
    if (!name) return skip_statement();
    std::vector<ValueLabel> labels;
    while (lexer_.peek().kind == Kind::Number) {
        const auto v = integer("the raw value");
        const auto label = string("the value's label");
        if (!v || !label) return skip_statement();
        labels.push_back({*v, *label});
    }
    if (lexer_.peek().kind == Kind::Identifier &&
        !is_keyword(lexer_.peek())) {  // a VAL_TABLE_ reference
        const Token table = lexer_.next();
        if (auto it = db_.value_tables.find(table.text); it != db_.value_tables.end())
            labels = it->second;
        else
            warning(table, fmt::format("no value table '{}'", table.text));
    }
    end_statement();
    const int index = message_by_raw_id(at, *raw, true);
    if (index < 0) return;
    auto& m = db_.messages[static_cast<std::size_t>(index)];
    const int si = signal_index(m, *name);
    if (si < 0)
        return warning(sig_at, fmt::format("message '{}' has no signal '{}'", m.name, *name));
    std::sort(labels.begin(), labels.end(), [](auto& a, auto& b) { return a.value < b.value; });
    m.signals[static_cast<std::size_t>(si)].labels = std::move(labels);
}

// 8.3: SIG_VALTYPE_ <id> <signal> : 0|1|2|3;  (1 = IEEE float, 2 = IEEE double)
void DbcParser::signal_value_type() {
    const Token at = lexer_.peek();
    const auto raw = unsigned_number("the message ID");
    if (!raw) return skip_statement();
    const Token sig_at = lexer_.peek();
    const auto name = identifier("the signal name");
    if (!name) return skip_statement();
    if (lexer_.peek().punct(':')) lexer_.next();
    const Token type_at = lexer_.peek();
    const auto type = unsigned_number("the value type (0 integer, 1 float, 2 double)");
    if (!type || !end_statement()) return;
    const int index = message_by_raw_id(at, *raw, true);
    if (index < 0) return;
    auto& m = db_.messages[static_cast<std::size_t>(index)];
    const int si = signal_index(m, *name);
    if (si < 0)
        return warning(sig_at, fmt::format("message '{}' has no signal '{}'", m.name, *name));
    auto& s = m.signals[static_cast<std::size_t>(si)];
    if (*type == 1 || *type == 2) {
        const std::uint32_t bits = *type == 1 ? 32 : 64;
        if (s.length != bits)
            return error(type_at,
                         fmt::format("signal '{}' is {} bits long, but a {} needs {}", s.name,
                                     s.length, *type == 1 ? "float" : "double", bits));
        s.type = *type == 1 ? ValueType::Float32 : ValueType::Float64;
    } else if (*type != 0) {
        warning(type_at,
                fmt::format("unknown signal value type {}; the signal stays an integer", *type));
    }
}

// SG_MUL_VAL_ <id> <signal> <multiplexor> <from>-<to>{, <from>-<to>};  (extended multiplexing)
void DbcParser::extended_multiplexing(const Token& k) {
    const Token at = lexer_.peek();
    const auto raw = unsigned_number("the message ID");
    if (!raw) return skip_statement();
    MuxRef ref;
    ref.where = k;
    auto signal_name = identifier("the multiplexed signal");
    auto switch_name = signal_name ? identifier("the multiplexor signal") : std::nullopt;
    if (!switch_name) return skip_statement();
    ref.signal = *signal_name;
    ref.multiplexor = *switch_name;
    for (;;) {
        const auto from = unsigned_number("the start of a multiplexor range");
        if (!from || !expect('-', "between the ends of a range")) return skip_statement();
        const auto to = unsigned_number("the end of a multiplexor range");
        if (!to) return skip_statement();
        ref.ranges.emplace_back(std::min(*from, *to), std::max(*from, *to));
        if (!lexer_.peek().punct(',')) break;
        lexer_.next();
    }
    if (!end_statement()) return;
    ref.message = message_by_raw_id(at, *raw, true);
    if (ref.message >= 0) mux_refs_.push_back(std::move(ref));
}

// 8.4: BO_TX_BU_ <id> : <node>{,<node>};
void DbcParser::message_senders() {
    const Token at = lexer_.peek();
    const auto raw = unsigned_number("the message ID");
    if (!raw || !expect(':', "after the message ID")) return skip_statement();
    std::vector<std::string> nodes;
    while (lexer_.peek().kind == Kind::Identifier) {
        nodes.emplace_back(lexer_.next().text);
        if (lexer_.peek().punct(',')) lexer_.next();
    }
    if (!end_statement()) return;
    const int index = message_by_raw_id(at, *raw, true);
    if (index >= 0) db_.messages[static_cast<std::size_t>(index)].senders = std::move(nodes);
}

// SIG_GROUP_ <id> <name> <repetitions> : <signal> {<signal>};  (accepted; names kept)
void DbcParser::signal_group() {
    if (!unsigned_number("the message ID")) return skip_statement();
    const auto name = identifier("the signal group name");
    if (!name) return skip_statement();
    db_.signal_groups.push_back(*name);
    skip_statement();
}

// 9: EV_ <name> : <type> [<min>|<max>] "<unit>" <initial> <id> <access> <nodes>;  (accepted)
void DbcParser::environment_variable() {
    const auto name = identifier("the environment variable name");
    if (!name) return skip_statement();
    db_.environment_variables.push_back(*name);
    skip_statement();
}

}  // namespace fovea::adapters::can::detail
