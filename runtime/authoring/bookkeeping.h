#pragma once
// Signals that keep a protocol honest rather than describe the machine: rolling
// counters, alive counters, checksums and CRCs, sequence IDs and reserved bits (AUTOSAR E2E
// protection, VW's "BZ" message counters, NMEA 2000 fast-packet sequence counters). A generated
// project decodes them like every signal but puts none on an instrument: an operator has no use for
// a number that counts 0..15 forever. Thread contract: pure functions, any thread.

#include <string_view>

#include "adapters/can/dbc.h"

namespace fovea::runtime::authoring {

// By name: the name split into words (at '_' and lower-to-upper case changes, trailing
// numbers, MSB and LSB dropped) ends with COUNTER, CNT, CHECKSUM, CHKSUM, CRC, ALIVE, BZ
// or RESERVED (unused bits), or starts with COUNTER, CHECKSUM, CRC or ZAEHLER
// ("COUNTER_1", "Zaehler_Motor_6"), or ends with a word ending in CHECKSUM ("XCHECKSUM"),
// or is SID (NMEA 2000's sequence ID).
bool bookkeeping_name(std::string_view name);

// By name, or by the DBC's own word where it gives one: SigType MessageCounter or
// MessageChecksum (J1939 DBCs), GenSigFuncType naming a counter or checksum (AUTOSAR).
bool is_bookkeeping(const adapters::can::DbcSignal& signal);

}  // namespace fovea::runtime::authoring
