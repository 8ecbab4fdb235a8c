#include "layouts/anchoring.h"

#include <algorithm>
#include <cmath>

namespace fovea::layouts {

void project_anchors(const models::scene::OrbitCamera& camera, std::span<const glm::vec3> anchors,
                     glm::vec2 screen, std::vector<models::scene::ScreenPoint>& out) {
    const models::scene::Projector projector(camera, screen);
    out.resize(anchors.size());
    for (std::size_t i = 0; i < anchors.size(); ++i) out[i] = projector.project(anchors[i]);
}

LeaderLine leader_line(const Rect& instrument, const models::scene::ScreenPoint& anchor) {
    LeaderLine line;
    line.from = anchor.pixel;
    line.to = instrument.centre();
    if (!anchor.on_screen || instrument.contains(anchor.pixel)) return line;
    // Walk from the centre towards the anchor until the first border: the smaller of
    // the two parameters at which the ray leaves the rectangle's slabs.
    const glm::vec2 d = anchor.pixel - line.to;
    float t = 1.0f;
    if (std::abs(d.x) > 0.0f) t = std::min(t, instrument.w * 0.5f / std::abs(d.x));
    if (std::abs(d.y) > 0.0f) t = std::min(t, instrument.h * 0.5f / std::abs(d.y));
    line.to += d * t;
    line.drawn = true;
    return line;
}

}  // namespace fovea::layouts
