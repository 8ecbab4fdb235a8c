#include "layouts/focus.h"

#include <glm/geometric.hpp>

namespace fovea::layouts {

float interest(const FocusArea& area, glm::vec2 point) {
    const float distance = glm::length(point - area.centre);
    if (!(distance > area.inner_radius)) return 1.0f;  // also NaN-safe: NaN counts as inside
    if (distance >= area.outer_radius) return 0.0f;
    const float t = (area.outer_radius - distance) / (area.outer_radius - area.inner_radius);
    return t * t * (3.0f - 2.0f * t);
}

float interest(const FocusArea& area, const Rect& r) {
    return interest(area, closest_point(r, area.centre));
}

glm::vec2 focus_point(FocusPlace place, glm::vec2 screen) {
    constexpr float kGolden = 0.381966f;  // 1 - 1/phi
    return place == FocusPlace::Centre ? screen * 0.5f : screen * kGolden;
}

}  // namespace fovea::layouts
