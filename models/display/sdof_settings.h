#pragma once
// [sdof]: semantic depth of field (thesis chapter 6) for the signal overview panel and,
// if asked, the board (instruments/sdof runs on these). Blurs are in pixels; relevance
// is the signal's DOI. The display calibration is not here: it is the user's setting
// (QSettings), because it depends on the screen, not the plant. Plain data: any thread.

#include <cstdint>

#include "models/location.h"

namespace fovea::models::display {

// The blur function's parameters (thesis Fig. 6.3); instruments/sdof/blur_function.h
// derives its gradient from them.
struct BlurParameters {
    float threshold = 0.5f;  // t: relevance at or above it is sharp
    float step = 2.0f;       // h: the blur just below t
    float max_blur = 8.0f;   // b_max: the blur at relevance 0

    bool operator==(const BlurParameters&) const = default;
};

struct SdofSettings {
    models::Location where;
    bool present = false;  // the file has an [sdof] table (the writer writes one when set)
    bool enabled = true;   // blur the overview panel by relevance (false: drawn sharp)
    bool board = false;    // also blur the board's context instruments by their DOI
    BlurParameters blur;
    std::int64_t transition_ns = 400'000'000;  // blur changes are animated this long
    bool auto_focus = true;                    // all sharp after an idle time
    std::int64_t auto_focus_after_ns = 10'000'000'000;
    std::int64_t window_ns = 60'000'000'000;  // what an overview sparkline spans
    int passes = 3;  // box passes: 1 box, 2 triangle, 3 close to a Gaussian
    float reduce_above =
        10.0f;  // blurs above this (px) are filtered at reduced resolution; 0: never

    bool operator==(const SdofSettings&) const = default;
};

}  // namespace fovea::models::display
