#pragma once
// A CAN database (Vector DBC) as loaded: messages, their signals with byte order,
// scaling, multiplexing and value labels, and the attributes Fovea uses
// (GenMsgCycleTime as the expected period, VFrameFormat for CAN FD and J1939,
// ProtocolType J1939, System*LongSymbol for names longer than 32 characters).
//
// The parser is lenient where real tools are (cantools' non-strict mode is the
// reference): problems that leave the rest usable are warnings (a signal outside its
// message, overlapping signals, a DLC that is not a legal length, a reference to an
// unknown message); what cannot be used is an error and is left out (a standard ID
// above 0x7FF, a signal longer than 64 bits). Syntax errors skip to the next statement.
// Every message reads "file:line:col: error|warning: text".
// Thread contract: a Database is plain data; once loaded it is read-only and may be
// shared by any threads.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "models/diagnostic.h"

namespace fovea::adapters::can {

enum class ByteOrder : std::uint8_t { LittleEndian /* Intel, @1 */, BigEndian /* Motorola, @0 */ };
enum class ValueType : std::uint8_t { Integer, Float32, Float64 };  // SIG_VALTYPE_ 0, 1, 2

// What BA_DEF_ declares; values are kept as written (numbers as double, enums by label).
struct DbcAttributeValue {
    std::optional<double> number;
    std::string text;  // STRING value or ENUM label
};

struct ValueLabel {
    std::int64_t value;  // raw value (as the signed or unsigned integer the DBC wrote)
    std::string label;
};

struct DbcSignal {
    std::string name;
    std::uint32_t start_bit = 0;  // DBC numbering: LSB for Intel, MSB (sawtooth) for Motorola
    std::uint32_t length = 0;     // 1..64 bits
    ByteOrder order = ByteOrder::LittleEndian;
    bool is_signed = false;
    ValueType type = ValueType::Integer;
    double factor = 1.0;
    double offset = 0.0;
    double min = 0.0;
    double max = 0.0;
    std::string unit;  // UTF-8 (cp1252 input is converted)
    std::vector<std::string> receivers;
    std::string comment;
    std::vector<ValueLabel> labels;  // sorted by value
    // BA_ "name" SG_ values set on this signal (SigType, GenSigFuncType, SPN, ...).
    std::map<std::string, DbcAttributeValue, std::less<>> attributes;

    // Multiplexing: `multiplexor` is true for a switch ("M", or "mNM" for a switch that
    // is itself multiplexed). A multiplexed signal is present when its switch (index into
    // the message's signals) is present and holds a raw value in one of `mux_ranges`
    // (inclusive; from "mN" or from SG_MUL_VAL_).
    bool multiplexor = false;
    int mux_switch = -1;  // -1: not multiplexed, always present
    std::vector<std::pair<std::uint64_t, std::uint64_t>> mux_ranges;

    int line = 0;
    int column = 0;
};

struct DbcMessage {
    std::uint32_t id = 0;  // without the 0x80000000 extended flag
    bool extended = false;
    std::string name;
    std::uint32_t size = 0;  // bytes, as BO_ declares it (DLC 0..8, or an FD length up to 64)
    std::string transmitter;
    std::vector<std::string> senders;  // the transmitter and the other BO_TX_BU_ nodes
    std::vector<DbcSignal> signals;    // in file order
    std::string comment;
    std::int64_t cycle_time_ns = 0;  // GenMsgCycleTime; 0: event driven (never stale)
    bool fd = false;                 // VFrameFormat StandardCAN_FD / ExtendedCAN_FD, or size > 8
    bool j1939 = false;              // VFrameFormat J1939PG
    int line = 0;
    int column = 0;
};

struct Database {
    std::string file;
    std::string version;
    std::vector<std::string> nodes;
    std::vector<DbcMessage> messages;  // in file order
    std::map<std::string, std::vector<ValueLabel>, std::less<>> value_tables;
    std::map<std::string, DbcAttributeValue, std::less<>>
        attributes;  // database-level BA_ and defaults
    std::vector<std::string> environment_variables;
    std::vector<std::string> signal_groups;
    bool j1939 = false;  // ProtocolType "J1939"

    const DbcMessage* find_message(std::string_view name) const;
};

// Parses DBC text. Appends problems to `diagnostics`; returns the database (possibly
// missing the parts that had errors). `file` labels the messages.
Database parse_dbc(std::string_view text, const std::string& file,
                   models::Diagnostics& diagnostics);
// Reads and parses a file; nullopt (with an error) only when it cannot be read.
std::optional<Database> load_dbc(const std::filesystem::path& path,
                                 models::Diagnostics& diagnostics);

// J1939 parameter group number of a 29-bit identifier (SAE J1939-21 5.1.2): PDU1
// (PF < 240) drops the destination address.
inline std::uint32_t j1939_pgn(std::uint32_t id29) {
    const std::uint32_t pgn = (id29 >> 8) & 0x3FFFF;
    return ((pgn >> 8) & 0xFF) < 240 ? pgn & 0x3FF00 : pgn;
}

}  // namespace fovea::adapters::can
