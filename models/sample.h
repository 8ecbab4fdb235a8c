#pragma once
// One observation of one signal.

#include <cstdint>

#include "models/quality.h"

namespace fovea::models {

// Dense index into the SignalRegistry, assigned in registration order.
using SignalId = std::uint32_t;
inline constexpr SignalId kInvalidSignal = 0xFFFFFFFFu;
// Not a signal: a sample with this id is a source's promise that nothing at or before
// its t_ns follows (a replay paused, or waiting out a gap in its log). The engine moves
// data time there, so what is due by then (alarm delays, staleness) shows while the
// replay stands still; nothing is stored.
inline constexpr SignalId kDataTimeMark = 0xFFFFFFFEu;

struct Sample {
    std::int64_t t_ns = 0;  // data time: capture time from the source, ns since the Unix epoch
                            // (or since the start of a simulated or replayed session)
    double value = 0.0;     // physical value (after scale and offset)
    SignalId signal = kInvalidSignal;
    Quality quality;
};
// Fits in 24 bytes so a ring slot is three machine words.
static_assert(sizeof(Sample) == 24);

// A kDataTimeMark at t_ns (see above).
inline Sample data_time_mark(std::int64_t t_ns) {
    return {t_ns, 0.0, kDataTimeMark, {}};
}

}  // namespace fovea::models
