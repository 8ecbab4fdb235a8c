#pragma once
// Paints one board frame: the wireframe model or the muted backdrop, anchor dots, leader lines and
// the instruments at their level of detail (cross-fading while a level changes), with the lens
// outline and pin marks. The window's paintEvent and `fovea render` both call paint_board(), so a
// headless render is exactly what the window shows; with the context blurred the window splits the
// same steps in two (prepare_blurred_frame() on the GUI thread, finish_blurred_frame() on the blur
// worker). Thread contract: GUI thread (instrument caches), except finish_blurred_frame().

#include <cstdint>
#include <optional>
#include <vector>

#include <QImage>
#include <QPainter>
#include <QPoint>
#include <QRectF>
#include <QSizeF>

#include "instruments/sdof/board_blur.h"
#include "instruments/sdof/settings.h"
#include "layouts/board_layout.h"
#include "layouts/focus.h"
#include "models/scene/camera.h"
#include "runtime/app/board/board_content.h"
#include "runtime/app/board/board_inputs.h"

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
    // Semantic depth of field in a still picture (paint_board() into an image): context
    // instruments blurred by their DOI. Null (or switched off in its settings): every
    // instrument sharp.
    instruments::sdof::BoardBlur* blur = nullptr;
};

void paint_board(QPainter& painter, QSizeF size, const BoardPaintInput& in);
// The same into an image (its device pixel ratio respected), where the instruments can
// be blurred: each is painted into a layer of its own and composited by `in.blur` as a
// still (no animation, no auto-focus: `fovea render`).
void paint_board(QImage& image, QSizeF size, const BoardPaintInput& in);

// What is drawn over the instruments, as plain values (a worker draws them too).
struct BoardOverlays {
    std::vector<QRectF> pins;  // instruments with a pin mark
    std::optional<layouts::FocusArea> lens;
    bool fit_notice = false;  // not every instrument fits: lower levels shown
};
BoardOverlays overlays_of(const BoardPaintInput& in);
void paint_overlays(QPainter& painter, QSizeF size, const BoardOverlays& overlays);

// Each instrument in a layer of its own (device pixels, a margin its blur can spread
// into, layer_margin()), low interest first.
struct InstrumentLayers {
    std::vector<QImage> images;
    std::vector<QPoint> origins;  // each image's top-left pixel on the board
    std::vector<float> doi;
    std::vector<instruments::sdof::InstrumentLayer> views() const;  // valid while this lives
};
int layer_margin(const models::display::SdofSettings& settings);

// One blurred board frame handed from the GUI thread to the blur worker. Everything in
// it is owned (implicitly shared images nobody else holds, copied overlays), so the
// worker touches nothing of the board's.
struct BlurredFrame {
    QSizeF size;   // logical pixels
    QImage board;  // the scene (background, wireframe, anchors); then the whole frame
    InstrumentLayers layers;
    BoardOverlays overlays;
};
// GUI thread: the scene and the instrument layers painted (instruments cache per thread
// of use, so they are painted here), the overlays copied.
BlurredFrame prepare_blurred_frame(QSizeF size, qreal device_pixel_ratio, const BoardPaintInput& in,
                                   const models::display::SdofSettings& settings);
// Any thread (the owner of `blur`): the layers composited over the scene by their DOI,
// animated at `display_now_ns`, then the overlays; `frame.board` is the result. The
// same steps as paint_board() into an image.
void finish_blurred_frame(BlurredFrame& frame, instruments::sdof::BoardBlur& blur,
                          std::int64_t display_now_ns);

}  // namespace fovea::runtime::app::board
