#include "instruments/sdof/blur_function.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace fovea::instruments::sdof {

float BlurFunction::gradient() const {
    if (slope > 0.0f) return slope;
    if (threshold <= 0.0f) return 0.0f;
    return (max_blur - step) / threshold;
}

float BlurFunction::operator()(float r) const {
    if (std::isnan(r)) return 0.0f;
    r = std::clamp(r, 0.0f, 1.0f);
    if (r >= threshold) return 0.0f;
    return std::min(max_blur, step + gradient() * (threshold - r));
}

Adapted adapt(const BlurFunction& f, const Calibration& c, std::span<const float> relevance) {
    Adapted out{f, true};
    BlurFunction& b = out.blur;
    b.step = std::max(b.step, c.min_visible_blur);
    b.max_blur = std::max(b.max_blur, b.step);
    if (c.min_blur_difference <= 0.0f) return out;

    std::vector<float> levels;
    levels.reserve(relevance.size());
    for (float r : relevance) {
        if (std::isnan(r)) continue;
        r = std::clamp(r, 0.0f, 1.0f);
        if (r < b.threshold) levels.push_back(r);
    }
    std::sort(levels.begin(), levels.end());
    // Levels closer than this are the same level (float noise from DOI smoothing).
    constexpr float kSameLevel = 1e-4f;
    float smallest_gap = 2.0f;
    for (std::size_t i = 1; i < levels.size(); ++i) {
        const float gap = levels[i] - levels[i - 1];
        if (gap > kSameLevel) smallest_gap = std::min(smallest_gap, gap);
    }
    if (smallest_gap > 1.0f) return out;  // fewer than two distinct blurred levels

    const float g = b.gradient();
    const float needed = c.min_blur_difference / smallest_gap;
    if (g >= needed) return out;
    // The steepest gradient that keeps the least relevant item present within b_max.
    const float span = b.threshold - levels.front();
    const float steepest = span > 0.0f ? (b.max_blur - b.step) / span : g;
    b.slope = std::max(g, std::min(needed, steepest));
    out.differences_visible = b.slope * smallest_gap >= c.min_blur_difference * (1.0f - 1e-5f);
    return out;
}

const char* validate(const BlurFunction& f) {
    if (!std::isfinite(f.threshold) || f.threshold < 0.0f || f.threshold > 1.0f)
        return "the threshold t must lie in [0, 1]";
    if (!std::isfinite(f.step) || f.step < 0.0f)
        return "the step height h must be zero or more pixels";
    if (!std::isfinite(f.max_blur) || f.max_blur < f.step)
        return "the maximum blur b_max must be at least the step height h";
    if (!std::isfinite(f.slope) || f.slope < 0.0f)
        return "the gradient g must be zero (derived) or positive";
    return nullptr;
}

}  // namespace fovea::instruments::sdof
