#pragma once
// The DBC statement parser behind parse_dbc() (dbc.h): one reader per statement kind,
// then a pass that resolves attributes, multiplexing and long names and checks layout.

#include <map>
#include <string>
#include <vector>

#include "adapters/can/dbc.h"
#include "adapters/can/detail/dbc_lexer.h"

namespace fovea::adapters::can::detail {

// Frame bit positions (byte * 8 + bit, bit 0 = LSB) a signal covers, in order from its
// least significant bit for Intel and from its most significant bit for Motorola.
// Stops (returning false) at the first position that `visit` refuses.
template <class Visit>
bool for_each_bit(const DbcSignal& s, Visit visit) {
    int pos = static_cast<int>(s.start_bit);
    for (std::uint32_t k = 0; k < s.length; ++k) {
        if (!visit(pos)) return false;
        if (s.order == ByteOrder::LittleEndian)
            ++pos;
        else
            pos = pos % 8 == 0 ? pos + 15 : pos - 1;  // Motorola: down the byte, then into the next
    }
    return true;
}

// The positions for_each_bit visits, collected (for tests and tools).
inline void for_each_bit_positions(const DbcSignal& s, std::vector<int>& out) {
    for_each_bit(s, [&](int pos) {
        out.push_back(pos);
        return true;
    });
}

class DbcParser {
  public:
    DbcParser(std::string_view text, const std::string& file, models::Diagnostics& diagnostics);
    Database run();

  private:
    using Token = DbcToken;
    struct AttributeDef {
        std::string object;  // "", "BU_", "BO_", "SG_", "EV_"
        std::string type;    // INT HEX FLOAT STRING ENUM
        std::vector<std::string> enum_values;
        std::optional<DbcAttributeValue> default_value;
    };
    struct MuxRef {  // one SG_MUL_VAL_
        int message;
        std::string signal, multiplexor;
        std::vector<std::pair<std::uint64_t, std::uint64_t>> ranges;
        Token where;
    };
    struct MessageExtra {
        std::map<std::string, DbcAttributeValue, std::less<>> attributes;
        std::vector<int> mux_value;  // per signal: the N of "mN", -1 if none
        std::map<std::string, std::string> signal_long_names;  // short -> long
        // BA_ values on signals, by the signal's short name.
        std::map<std::string, std::map<std::string, DbcAttributeValue, std::less<>>>
            signal_attributes;
    };

    // statements
    void statement(const Token& keyword);
    void message(const Token& keyword);
    void signal(const Token& keyword);
    void comment();
    void attribute_definition(bool relation);
    void attribute_default();
    void attribute_value();
    void value_table();
    void value_labels(const Token& keyword);
    void signal_value_type();
    void extended_multiplexing(const Token& keyword);
    void message_senders();
    void signal_group();
    void environment_variable();

    // resolution
    void finish();
    void finish_message(DbcMessage& m, MessageExtra& extra, int index);
    void check_layout(const DbcMessage& m);

    // tokens
    bool is_keyword(const Token& t) const;
    void skip_statement();
    bool expect(char punct, const char* what);
    std::optional<double> number(const char* what);
    std::optional<std::uint64_t> unsigned_number(const char* what);
    std::optional<std::int64_t> integer(const char* what);
    std::optional<std::string> identifier(const char* what);
    std::optional<std::string> string(const char* what);
    std::optional<DbcAttributeValue> attribute_literal();
    bool end_statement();  // the ';' (a missing one is a warning)
    int message_by_raw_id(const Token& at, std::uint64_t raw, bool warn);
    int signal_index(const DbcMessage& m, std::string_view name) const;

    void error(const Token& t, std::string message);
    void warning(const Token& t, std::string message);
    void warning_at(int line, int column, std::string message);

    DbcLexer lexer_;
    const std::string& file_;
    models::Diagnostics& diagnostics_;
    Database db_;
    std::vector<MessageExtra> extra_;
    std::map<std::uint32_t, int> by_raw_id_;  // BO_ id as written (with the extended flag)
    std::map<std::string, AttributeDef, std::less<>> attribute_defs_;
    std::vector<MuxRef> mux_refs_;
    std::map<std::string, std::string> node_long_names_;
    std::uint64_t independent_raw_id_ = ~std::uint64_t{0};  // VECTOR__INDEPENDENT_SIG_MSG
    int current_message_ = -1;  // index of the last BO_, -1 inside a skipped one
    bool skipping_message_ = false;
};

}  // namespace fovea::adapters::can::detail
