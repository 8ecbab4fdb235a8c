#pragma once
// Where signals dropped on the board are anchored (edit mode, issue #20 item 5): on a 2D
// board the point of the board's plane under the pointer, inside the backdrop when there
// is one; on a 3D board a point of the model under the pointer. The model is a wireframe
// (models/scene/mesh.h has edges, no faces), so its surface is picked as its edges: of
// the edges passing within kPickRadiusPx of the pointer on screen, the frontmost, at
// its point nearest the pointer, moved into the plane facing the camera so it lies
// exactly under the pointer. Nothing of the model or backdrop there: none.
// Thread contract: pure, any thread.

#include <optional>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "models/scene/camera.h"
#include "runtime/app/board/board_content.h"

namespace fovea::runtime::app::board {

inline constexpr float kPickRadiusPx = 16.0f;

// The model (or backdrop) point under `pixel` on a board of `screen` pixels.
std::optional<glm::vec3> drop_point(const BoardContent& content,
                                    const models::scene::OrbitCamera& camera, glm::vec2 screen,
                                    glm::vec2 pixel);

}  // namespace fovea::runtime::app::board
