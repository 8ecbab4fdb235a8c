#pragma once
// Relevance to blur, after Kosara, Miksch and Hauser, "Semantic Depth of Field"
// (InfoVis 2001; thesis chapter 6). Each item has a relevance r in [0, 1] (Fovea uses
// its degree of interest); blur(r) gives its blur diameter b in pixels (section 6.3.2,
// Fig. 6.3): items at or above the threshold t are sharp, just below t the blur jumps
// by the step height h, and it then rises linearly with the gradient g to b_max at
// r = 0. The user sets t, h and b_max; g is derived (or adapted, see below).
// Pure functions and plain values: any thread.

#include <span>

#include "models/display/sdof_settings.h"

namespace fovea::instruments::sdof {

// The defaults are those of a project's [sdof] section.
struct BlurFunction {
    float threshold = models::display::BlurParameters{}.threshold;  // t: r >= t is sharp
    float step = models::display::BlurParameters{}.step;  // h, pixels: the blur just below t
    // b_max, pixels: the blur at r = 0 (never exceeded)
    float max_blur = models::display::BlurParameters{}.max_blur;
    // g, pixels per unit of relevance. 0: derived, (b_max - h) / t, so that r = 0 gets
    // exactly b_max. adapt() sets it steeper when the calibration asks for it.
    float slope = 0.0f;

    float gradient() const;
    // b for relevance r. r is clamped to [0, 1]; a NaN relevance is drawn sharp, so a
    // bug upstream never hides an item.
    float operator()(float r) const;
};

// The two blur levels of section 6.5.1, measured for one screen and viewing distance
// and kept in the user's settings (never in a project file: they describe the
// display, not the plant). 0 means "not calibrated".
struct Calibration {
    float min_visible_blur = 0.0f;     // the least b that looks clearly unsharp
    float min_blur_difference = 0.0f;  // the least difference in b that can be told apart
};

// Output adaptation (section 6.5.1): the step is at least the minimal visible blur
// (b_max grows with it if needed), and if two relevance levels present in this image
// would be blurred less than the minimal difference apart, the gradient is raised, as
// far as the least relevant item present still stays within b_max. Relevance values
// at or above t (sharp) and NaN do not take part.
struct Adapted {
    BlurFunction blur;
    bool differences_visible = true;  // false: b_max is too small to separate every level
};
Adapted adapt(const BlurFunction& f, const Calibration& c, std::span<const float> relevance);

// Checks a function a user wrote; returns nullptr when it is usable, or what is wrong.
const char* validate(const BlurFunction& f);

}  // namespace fovea::instruments::sdof
