#include "instruments/sdof/settings.h"

#include <algorithm>

namespace fovea::instruments::sdof {

BlurFunction blur_function(const models::display::SdofSettings& s) {
    return {.threshold = s.blur.threshold, .step = s.blur.step, .max_blur = s.blur.max_blur};
}

DepthOfFieldConfig depth_of_field_config(const models::display::SdofSettings& s,
                                         const Calibration& calibration) {
    return {.blur = blur_function(s),
            .calibration = calibration,
            .transition_ns = s.transition_ns,
            .auto_focus = s.auto_focus,
            .auto_focus_after_ns = s.auto_focus_after_ns};
}

CompositorConfig compositor_config(const models::display::SdofSettings& s) {
    return {.threads = kThreads,
            .passes = std::clamp(s.passes, 1, 3),
            .reduce_above = std::max(0.0f, s.reduce_above)};
}

}  // namespace fovea::instruments::sdof
