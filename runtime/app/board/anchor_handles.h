#pragma once
// Edit mode's handles on the board: a ring at every anchor a group is placed at, which
// the operator drags to move the anchor. Thread contract: GUI thread only.

#include <QPainter>
#include <QPointF>
#include <optional>
#include <string>

#include <glm/vec2.hpp>

#include "models/scene/camera.h"
#include "runtime/app/board/board_content.h"

namespace fovea::runtime::app::board {

// The anchor (by name) whose handle is under `pos` within a few pixels, nearest first.
std::optional<std::string> anchor_at(const BoardContent& content,
                                     const models::scene::OrbitCamera& camera, glm::vec2 screen,
                                     QPointF pos);

// One ring per anchor in use, `dragged` (if any) filled.
void paint_anchor_handles(QPainter& painter, const BoardContent& content,
                          const models::scene::OrbitCamera& camera, glm::vec2 screen,
                          const std::string& dragged);

}  // namespace fovea::runtime::app::board
