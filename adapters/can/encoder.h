#pragma once
// Writes physical values into payloads as a DBC signal describes them: the inverse of
// the decoder, for the simulator and for tests. Not on a hot path: it walks the bits.
// Thread contract: none (pure functions).

#include <cstdint>
#include <span>

#include "adapters/can/dbc.h"

namespace fovea::adapters::can {

// Encodes `physical` into `data` (64 bytes) at the signal's bits: raw = round((physical
// - offset) / factor), clamped to what the signal's bits hold. Returns false when the
// value had to be clamped (or is not a number: then 0 is written).
bool encode_signal(const DbcSignal& s, double physical, std::span<std::uint8_t, 64> data);

}  // namespace fovea::adapters::can
