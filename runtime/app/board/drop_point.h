#pragma once
// Where signals dropped on the board are anchored (edit mode, issue #20 item 5): on a 2D
// board the point of the board's plane under the pointer, inside the backdrop when there
// is one; on a 3D board the point of the model's surface under the pointer: where the
// ray from the camera through the pointer first meets one of the model's faces (the
// nearest visible face; the faces' BVH, models/scene/triangle_bvh.h), so a drop on the
// middle of a face lands on that face. A model of lines only (OBJ `l`, no faces) is
// picked on its edges instead: of the edges passing within kPickRadiusPx of the
// pointer on screen, the frontmost, at its point nearest the pointer, moved into the
// plane facing the camera so it lies exactly under the pointer. Nothing of the model or
// backdrop there: none.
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
