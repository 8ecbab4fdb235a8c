#pragma once
// Everything a project's [sdof] section says, as one plain value for this module
// (which cannot include runtime/project.h): the blur function (t, h, b_max; the
// gradient derived), its animation and auto-focus, the sparkline window and the
// compositor's passes. settings_from_project() copies runtime::SdofConfig field by
// field; tests/sdof checks it against the real struct, so a renamed key breaks the
// build there rather than silently here. The display calibration is not part of it:
// it comes from the user's settings (calibration.h).
// Plain values: any thread.

#include <cstddef>
#include <cstdint>

#include "instruments/sdof/blur_function.h"
#include "instruments/sdof/compositor.h"
#include "instruments/sdof/depth_of_field.h"

namespace fovea::instruments::sdof {

struct SdofSettings {
    bool enabled = true;  // false: the overview is drawn sharp (relevance still frames tiles)
    bool board = false;   // blur the board's context instruments too (BoardBlur)
    BlurFunction blur;    // t, h and b_max; its defaults are the [sdof] ones
    std::int64_t transition_ns = 400'000'000;
    bool auto_focus = true;
    std::int64_t auto_focus_after_ns = 10'000'000'000;
    std::int64_t window_ns = 60'000'000'000;  // what a sparkline spans, in data time
    int passes = 3;
    float reduce_above = 10.0f;
    // Not from the project file:
    int threads = 2;  // compositor and tile painters, the calling thread included
    // Changed tiles painted per live tick at most (OverviewOptions::repaint_budget);
    // focus first, context catches up over the next ticks. 0: all, every tick.
    std::size_t repaint_per_tick = 32;
};

DepthOfFieldConfig depth_of_field_config(const SdofSettings& settings,
                                         const Calibration& calibration);
CompositorConfig compositor_config(const SdofSettings& settings);

// `project` is a runtime::SdofConfig (taken as a template so that this header needs
// nothing from runtime/).
template <class ProjectSdof>
SdofSettings settings_from_project(const ProjectSdof& project) {
    SdofSettings s;
    s.enabled = project.enabled;
    s.board = project.board;
    s.blur.threshold = static_cast<float>(project.threshold);
    s.blur.step = static_cast<float>(project.step);
    s.blur.max_blur = static_cast<float>(project.max_blur);
    s.transition_ns = project.transition_ns;
    s.auto_focus = project.auto_focus;
    s.auto_focus_after_ns = project.auto_focus_after_ns;
    s.window_ns = project.window_ns;
    s.passes = project.passes;
    s.reduce_above = static_cast<float>(project.reduce_above);
    return s;
}

}  // namespace fovea::instruments::sdof
