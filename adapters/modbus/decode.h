#pragma once
// Register contents to physical values and back, after the point's type, word and byte
// order, scale and offset.
// Thread contract: pure functions; any thread.

#include <cstdint>
#include <span>
#include <string>

#include "adapters/modbus/config.h"
#include "models/expected.h"
#include "models/quality.h"

namespace fovea::adapters::modbus {

// The raw value (before scale and offset) of a register point from exactly
// width_of(p.type) registers, as they came off the wire (each register big-endian,
// MODBUS Application Protocol §4.2). 64-bit integers beyond 2^53 lose precision.
double decode_raw(const PointConfig& p, std::span<const std::uint16_t> words);

// raw * scale + offset. A scale of 0.1, 0.01 ... divides by 10, 100 instead: the
// quotient is correctly rounded, so -1234 at scale 0.1 is exactly the double nearest
// -123.4 (multiplying by the inexact 0.1 gives -123.40000000000001).
double to_physical(const PointConfig& p, double raw);

// A decoded value's quality on its own: a non-finite float is a failed sensor (many
// devices report NaN for one); an enumeration value outside its table is out of range.
models::Quality value_quality(const PointConfig& p, double raw);

// The label of an enumeration value, or nullptr.
const std::string* label_of(const PointConfig& p, std::int64_t raw);

// For writes: the registers that hold `physical` (inverse of to_physical and
// decode_raw), or why not when the value does not fit the type. Bool points give one
// word, 0 or 1.
models::Expected<std::vector<std::uint16_t>, std::string> encode(const PointConfig& p,
                                                                 double physical);

}  // namespace fovea::adapters::modbus
