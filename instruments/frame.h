#pragma once
// The per-frame input of an instrument: what the application copies out of the
// process model's snapshot at its display tick. Plain data, Qt-free; the spans point
// into memory the caller keeps alive for the duration of one paint call.

#include <cstdint>
#include <limits>
#include <span>

#include "models/alarm_priority.h"
#include "models/quality.h"
#include "models/sample.h"

namespace fovea::instruments {

struct SourceInput {
    double value = std::numeric_limits<double>::quiet_NaN();  // current value; NaN: none yet
    models::Quality quality;
    models::AlarmPriority alarm = models::AlarmPriority::None;  // the most severe active alarm
    bool unacknowledged = false;  // the alarm cue flashes until acknowledged
    // Recent samples of this source, oldest first (a Ring::read_window over the
    // instrument's history window is enough; older samples are ignored).
    std::span<const models::Sample> history;
};

struct FrameInput {
    std::int64_t now_ns = 0;               // data time of this frame (same clock as the samples)
    std::span<const SourceInput> sources;  // in the order of the spec's sources
};

}  // namespace fovea::instruments
