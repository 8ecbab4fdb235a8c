#pragma once
// A 2D board's backdrop: the plant picture (a P&ID or mimic drawing; SVG through Qt
// SVG, PNG or JPEG through QImage) that the anchors are written on, in its pixels,
// origin top left. It is context, never focus, so it is drawn muted as ISA-101 asks of
// static graphics (high-performance HMI: low-contrast greys, colour kept for abnormal
// states): each pixel's ink (how far it is from white paper, times its opacity) becomes
// the opacity of one grey, the board's context grey, at most kInkOpacity. White paper
// turns into the board's background, black lines into a grey below the leader lines',
// and any colour of the drawing is dropped.
// Thread contract: loaded and drawn on the GUI thread; a Backdrop is a value (QImage is
// implicitly shared).

#include <filesystem>

#include <QImage>
#include <QSizeF>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "models/location.h"

namespace fovea::runtime::app::board {

struct Backdrop {
    QSizeF size;   // the picture's own size: the range of anchor positions, in pixels
    QImage muted;  // the muted picture, drawn over `size` (SVG: rasterised finer)
};

// The most a black line covers the background with the context grey: 0x22 grey
// background, 0x8a context grey, so lines come out about 0x50, well under the leader
// lines and instrument frames.
inline constexpr double kInkOpacity = 0.45;

// Fails with the backdrop's path and why (not a file Qt SVG or QImage can read, empty),
// at `where` (the [project] backdrop key).
models::Expected<Backdrop, models::Diagnostic> load_backdrop(const std::filesystem::path& file,
                                                             const models::Location& where);

// load_backdrop() for the commands without a window (check, new): Qt SVG lays out the
// picture's text with fonts, which need a QGuiApplication, so one is made for the call
// on the offscreen platform when none exists.
models::Expected<Backdrop, models::Diagnostic> load_backdrop_headless(
    const std::filesystem::path& file, const models::Location& where);

// The ISA-101 greys of `picture` (any format): see above.
QImage muted_backdrop(const QImage& picture);

}  // namespace fovea::runtime::app::board
