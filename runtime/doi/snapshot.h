#pragma once
// What crosses threads around the DOI engine: the screen state the GUI posts
// (FocusInput: viewport, pointer, where each group is drawn, pins) and the immutable
// result the engine thread publishes (DoiSnapshot).
// Plain values: any thread.

#include <cstdint>
#include <vector>

#include "models/sample.h"

namespace fovea::runtime::doi {

// Screen state from the GUI: pixels, origin top left.
struct FocusInput {
    struct Rect {
        float x = 0, y = 0, width = 0, height = 0;
        bool visible = false;
    };
    float viewport_width = 0, viewport_height = 0;
    bool pointer_inside = false;
    float pointer_x = 0, pointer_y = 0;
    std::vector<Rect> groups;  // by group index; missing or invisible: no spatial interest
    std::vector<models::SignalId> pinned;
    // The interest each entry of `pinned` gives, by position; an entry past its end is an
    // operator's pin (1). The explore panel's brush pins its signals with the brush's DOI
    // at the replay cursor (issue #22 item 4), so it raises them as a pin does, scaled.
    std::vector<float> pin_weights;
};

struct DoiSnapshot {
    std::int64_t t_ns = 0;
    std::uint64_t sequence = 0;
    std::vector<float> signals;       // by SignalId
    std::vector<float> groups;        // by group index, in project order
    std::vector<float> group_alarms;  // the alarm part of each group's DOI (DoiEngine)
};

}  // namespace fovea::runtime::doi
