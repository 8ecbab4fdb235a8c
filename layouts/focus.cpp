#include "layouts/focus.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace fovea::layouts {

namespace {

constexpr float kPhi = 1.6180339887f;

// 1 at or below `inner`, 0 at or beyond `outer`, smooth in between.
float falloff(float distance, float inner, float outer) {
    if (!(distance > inner)) return 1.0f;  // also NaN-safe: NaN counts as inside
    if (distance >= outer) return 0.0f;
    const float t = (outer - distance) / (outer - inner);
    return t * t * (3.0f - 2.0f * t);
}

}  // namespace

MagicLens magic_lens(glm::vec2 pointer, glm::vec2 screen, const LensConfig& config) {
    const float side = std::max(0.0f, std::min(screen.x, screen.y));
    const float inner = std::max(0.0f, config.radius) * side;
    return {pointer, inner, inner + std::max(0.0f, config.falloff) * side};
}

float interest(const MagicLens& lens, glm::vec2 point) {
    return falloff(glm::length(point - lens.centre), lens.inner_radius, lens.outer_radius);
}

float interest(const MagicLens& lens, const Rect& r) { return interest(lens, closest_point(r, lens.centre)); }

FocusRegion focus_region_at(glm::vec2 centre, glm::vec2 screen, const RegionConfig& config) {
    return {centre, glm::max(config.radii, glm::vec2(1e-6f)) * glm::max(screen, glm::vec2(0.0f)),
            std::max(0.0f, config.falloff)};
}

FocusRegion focus_region(FocusPlace place, glm::vec2 screen, const RegionConfig& config) {
    const glm::vec2 centre = place == FocusPlace::Centre ? screen * 0.5f
                                                         : glm::vec2(screen.x / kPhi, screen.y - screen.y / kPhi);
    return focus_region_at(centre, screen, config);
}

float interest(const FocusRegion& region, glm::vec2 point) {
    if (!(region.radii.x > 0.0f) || !(region.radii.y > 0.0f)) return 0.0f;
    // In units of the inner ellipse, the ellipse is the unit circle.
    const float r = glm::length((point - region.centre) / region.radii);
    return falloff(r, 1.0f, 1.0f + region.falloff);
}

float interest(const FocusRegion& region, const Rect& r) {
    // Scaling each axis keeps a rectangle a rectangle, so the nearest point in
    // ellipse units is the clamped centre, as for the lens.
    return interest(region, closest_point(r, region.centre));
}

}  // namespace fovea::layouts
