#pragma once
// A sample that arrived late (Eclipse Sparkplug 3.0.0, 6.4.5 is_historical: store and
// forward) travels from its source to the engine with kLateBit set in its signal id. The
// engine, the only reader of the ingest queue, takes the bit off and puts the sample into
// its history's past, out of the alarms' sight (runtime/engine.h); nothing after the
// engine sees the bit. Sample stays three words, and signal ids never reach 2^31.

#include "models/sample.h"

namespace fovea::models {

inline constexpr SignalId kLateBit = 0x8000'0000u;

inline Sample as_late(Sample s) {
    s.signal |= kLateBit;
    return s;
}
// kDataTimeMark and kInvalidSignal have the bit too, and are not late samples.
inline bool is_late(const Sample& s) {
    return (s.signal & kLateBit) != 0 && s.signal < kDataTimeMark;
}
inline Sample without_late_bit(Sample s) {
    s.signal &= ~kLateBit;
    return s;
}

}  // namespace fovea::models
