#pragma once
// 3D anchoring (thesis 7.3.1): instruments are not placed in the 3D world (they would
// become unreadable after projection) but at the screen projection of their anchor.
// This file turns anchors into screen points and gives the painter what it draws to
// tie an instrument to its anchor: the anchor dot and the leader line.
// Thread contract: pure functions, any thread.

#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "layouts/rect.h"
#include "models/scene/camera.h"

namespace fovea::layouts {

// Projects every anchor (model coordinates) for one frame; `out` is reused.
void project_anchors(const models::scene::OrbitCamera& camera, std::span<const glm::vec3> anchors,
                     glm::vec2 screen, std::vector<models::scene::ScreenPoint>& out);

// The line from the anchor dot to where it meets the instrument's border, on the way
// to the instrument's centre (the thesis joins dots and centres; stopping at the
// border keeps the line off the instrument's face).
struct LeaderLine {
    glm::vec2 from{0.0f};  // the anchor dot
    glm::vec2 to{0.0f};    // on the instrument's border
    bool drawn = false;    // false when the anchor lies on the instrument itself or is not visible
};

LeaderLine leader_line(const Rect& instrument, const models::scene::ScreenPoint& anchor);

}  // namespace fovea::layouts
