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

class QImage;

namespace fovea::instruments::sdof {
class BoardBlur;
}

namespace fovea::runtime::app::board {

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
    std::optional<layouts::FocusArea> lens;
    // Semantic depth of field on the board: context instruments blurred by their DOI.
    // Null (or switched off in its settings): every instrument sharp.
    instruments::sdof::BoardBlur* blur = nullptr;
    std::optional<std::int64_t> display_now_ns;  // the blur's animation clock; none: a still
};

void paint_board(QPainter& painter, QSizeF size, const BoardPaintInput& in);
// The same into an image (its device pixel ratio respected), where the instruments can
// be blurred: each is painted into a layer of its own and composited by `in.blur`.
void paint_board(QImage& image, QSizeF size, const BoardPaintInput& in);

}  // namespace fovea::runtime::app::board
