#pragma once
// What this module makes of a project's [sdof] settings (models/display/sdof_settings.h):
// the blur function, the depth-of-field animation and the compositor. The display
// calibration comes from the user's settings (calibration.h), never from the project.
// Plain values: any thread.

#include "instruments/sdof/blur_function.h"
#include "instruments/sdof/compositor.h"
#include "instruments/sdof/depth_of_field.h"
#include "models/display/sdof_settings.h"

namespace fovea::instruments::sdof {

// Threads that composite and paint tiles, the calling thread included.
inline constexpr int kThreads = 2;

BlurFunction blur_function(const models::display::SdofSettings& settings);
DepthOfFieldConfig depth_of_field_config(const models::display::SdofSettings& settings,
                                         const Calibration& calibration);
CompositorConfig compositor_config(const models::display::SdofSettings& settings);

}  // namespace fovea::instruments::sdof
