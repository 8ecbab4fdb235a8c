#pragma once
// Screen rectangles in pixels: origin top-left, y down, as the painter uses them.
// Value type, any thread.

#include <algorithm>

#include <glm/vec2.hpp>

namespace fovea::layouts {

struct Rect {
    float x = 0.0f;  // left
    float y = 0.0f;  // top
    float w = 0.0f;
    float h = 0.0f;

    static Rect centred(glm::vec2 centre, glm::vec2 size) {
        return {centre.x - size.x * 0.5f, centre.y - size.y * 0.5f, size.x, size.y};
    }
    glm::vec2 centre() const { return {x + w * 0.5f, y + h * 0.5f}; }
    glm::vec2 size() const { return {w, h}; }
    float right() const { return x + w; }
    float bottom() const { return y + h; }
    float area() const { return w * h; }
    bool contains(glm::vec2 p) const {
        return p.x >= x && p.x <= right() && p.y >= y && p.y <= bottom();
    }
    // Inside `outer`, edges included, with `slack` pixels of tolerance.
    bool inside(const Rect& outer, float slack = 0.0f) const {
        return x >= outer.x - slack && y >= outer.y - slack && right() <= outer.right() + slack &&
               bottom() <= outer.bottom() + slack;
    }
};

// The area two rectangles share (0 when they only touch).
inline float overlap_area(const Rect& a, const Rect& b) {
    const float w = std::min(a.right(), b.right()) - std::max(a.x, b.x);
    const float h = std::min(a.bottom(), b.bottom()) - std::max(a.y, b.y);
    return w > 0.0f && h > 0.0f ? w * h : 0.0f;
}

// The point of `r` closest to `p` (p itself when inside).
inline glm::vec2 closest_point(const Rect& r, glm::vec2 p) {
    return {std::clamp(p.x, r.x, r.right()), std::clamp(p.y, r.y, r.bottom())};
}

}  // namespace fovea::layouts
