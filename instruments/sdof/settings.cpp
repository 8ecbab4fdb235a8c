#include "instruments/sdof/settings.h"

#include <algorithm>

namespace fovea::instruments::sdof {

DepthOfFieldConfig depth_of_field_config(const SdofSettings& s, const Calibration& calibration) {
    return {.blur = s.blur,
            .calibration = calibration,
            .transition_ns = s.transition_ns,
            .auto_focus = s.auto_focus,
            .auto_focus_after_ns = s.auto_focus_after_ns};
}

CompositorConfig compositor_config(const SdofSettings& s) {
    return {.threads = std::max(1, s.threads),
            .passes = std::clamp(s.passes, 1, 3),
            .reduce_above = std::max(0.0f, s.reduce_above)};
}

}  // namespace fovea::instruments::sdof
