#pragma once
// Sparkplug B payloads (Eclipse Sparkplug 3.0.0, section 6.4) both ways, through the
// protobuf code generated from sparkplug_b.proto. Only this codec sees protobuf: the
// edge and the broker source work on these plain structs.
//
// Fovea's conventions on top of the specification (docs/deployment.md):
// - a metric's unit, range, expected period and description travel in its birth as the
//   properties "engUnit", "engLow", "engHigh" (as Ignition names them),
//   "expectedPeriodNs" and "description";
// - a sample's quality is the property "Quality", an OPC DA quality code (192 good,
//   0x40 uncertain, 0x00 bad, with the sub-status for the reason), left out when good;
// - timestamps are milliseconds since the Unix epoch (6.4.5); Fovea's nanoseconds within
//   the millisecond follow in the property "timestampNanos" when they are not zero, so
//   a sample crosses the broker with its exact time.
// Plain data and pure functions: any thread.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "models/expected.h"
#include "models/quality.h"

namespace fovea::adapters::sparkplug {

// 6.4.16: the data types a metric can have (the numeric and boolean ones are what a
// signal can be; the rest are recognised so a wrong one can be named).
enum class DataType : std::uint32_t {
    Unknown = 0,
    Int8 = 1,
    Int16 = 2,
    Int32 = 3,
    Int64 = 4,
    UInt8 = 5,
    UInt16 = 6,
    UInt32 = 7,
    UInt64 = 8,
    Float = 9,
    Double = 10,
    Boolean = 11,
    String = 12,
    DateTime = 13,
    Text = 14,
};
// A type whose values a signal can take (integers, floats, booleans).
bool is_numeric(DataType t);
std::string_view to_string(DataType t);

// A metric's value as it was on the wire: which member of the protobuf `value` oneof
// was set (none: no value, or is_null).
using WireValue =
    std::variant<std::monostate, std::uint32_t, std::uint64_t, float, double, bool, std::string>;

// The value as a number, read as `type` says (6.4.16: signed integers are stored as
// two's complement in int_value/long_value). Nullopt when the wire member does not fit
// the type (an Int32 sent as a string, a double sent for a boolean).
std::optional<double> numeric_value(const WireValue& v, DataType type);

struct Metric {
    std::string name;  // empty when only the alias is sent (NDATA after a birth)
    std::optional<std::uint64_t> alias;
    std::optional<std::int64_t> t_ns;       // nanoseconds since the epoch
    DataType datatype = DataType::Unknown;  // Unknown: not given (NDATA may leave it out)
    WireValue value;
    bool is_historical = false;  // store and forward: sent late (6.4.5)
    bool is_null = false;
    models::Quality quality;  // "Quality"
    // What the signal is (births).
    std::optional<std::string> unit;        // "engUnit"
    std::optional<double> low;              // "engLow"
    std::optional<double> high;             // "engHigh"
    std::optional<std::int64_t> period_ns;  // "expectedPeriodNs"
    std::optional<std::string> description;

    bool operator==(const Metric&) const = default;
};

struct Payload {
    std::optional<std::int64_t> t_ns;
    std::optional<std::uint64_t> seq;  // 0..255 (7.2): births, data and commands
    std::vector<Metric> metrics;

    bool operator==(const Payload&) const = default;
};

// Serialises `payload` into `out` (replacing what it held).
void encode(const Payload& payload, std::string& out);
std::string encode(const Payload& payload);
// Parses a payload; the error says why the bytes are not one (truncated, a wrong wire
// type, a timestamp out of range).
models::Expected<Payload, std::string> decode(std::span<const std::uint8_t> bytes);

// OPC DA quality codes for the "Quality" property (OPC DA 3.0, 6.8: QQSSSSLL).
std::int32_t opc_quality(models::Quality q);
models::Quality from_opc_quality(std::int64_t code);

}  // namespace fovea::adapters::sparkplug
