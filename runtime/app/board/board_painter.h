#pragma once
// Paints one board frame: the wireframe model, anchor dots, leader lines and the
// instruments at their level of detail (cross-fading while a level changes), with
// the lens outline and pin marks. The window's paintEvent and `fovea render` both
// call paint_board(), so a headless render is exactly what the window shows.
// Thread contract: GUI thread (instrument caches).

#include <optional>
#include <vector>

#include <QPainter>
#include <QSizeF>

#include "layouts/board_layout.h"
#include "layouts/focus.h"
#include "models/scene/camera.h"
#include "runtime/app/board/board_content.h"
#include "runtime/app/board/board_inputs.h"

namespace fovea::app::board {

// A group's level change in progress: from `from` to the frame's level, t in [0, 1].
struct LevelTransition {
    int from = -1;  // -1: none
    double t = 1.0;
};

struct BoardPaintInput {
    BoardContent& content;
    BoardInputs& inputs;
    const layouts::BoardFrame& frame;
    const models::scene::OrbitCamera& camera;
    const std::vector<LevelTransition>& transitions;  // per group (may be empty)
    const std::vector<char>& pinned;                  // per group (may be empty)
    std::optional<layouts::MagicLens> lens;
};

void paint_board(QPainter& painter, QSizeF size, const BoardPaintInput& in);

}  // namespace fovea::app::board
