#pragma once
// Paints one sparkline tile of the overview, sharp, into an image of the tile's size.
// The ISA-101 look of the board (instruments/style.h): grey context, colour only for
// the abnormal, each colour cue with a shape twin, one font (DejaVu Sans).
// Any thread, one image per thread.

#include <string_view>

#include <QImage>

#include "instruments/sdof/overview.h"

namespace fovea::instruments::sdof::detail {

struct TileStyle {
    bool relevant = false;   // r >= t: a lighter frame (focus is also shown by sharpness)
    std::string_view label;  // the name to show; empty: SignalTile::name
};

// `image` is Format_RGBA8888_Premultiplied; it is filled completely (opaque).
void paint_tile(QImage& image, const SignalTile& tile, const OverviewOptions& options,
                const TileStyle& style);

}  // namespace fovea::instruments::sdof::detail
