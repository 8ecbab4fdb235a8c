#pragma once
// Read-outs drawn from pre-rendered glyphs. A board redraws thousands of short numbers
// per frame; shaping each one (HarfBuzz, twice: to measure and to draw) costs more than
// the rest of an instrument's dynamic layer. Latin-1 glyphs are rendered once per font,
// colour and device pixel ratio, then blitted side by side by their advances (no
// kerning, which DejaVu Sans does not apply between digits). GUI thread only.

#include <QColor>
#include <QFont>
#include <QPainter>
#include <QRectF>
#include <QString>

namespace fovea::instruments::detail {

// Like draw_text() for one line (alignment flags, elided with "…" when too wide); falls
// back to draw_text() for characters beyond Latin-1 or a scaled painter.
void draw_readout(QPainter& p, const QRectF& box, int flags, const QString& text, const QFont& font,
                  const QColor& c);

// The width draw_readout() gives `text`.
double readout_width(const QString& text, const QFont& font);

}  // namespace fovea::instruments::detail
