#pragma once
// Small pre-rendered discs (bullets, needle hubs, LED lamps): antialiased ellipses are
// among the slowest things QPainter's raster engine draws (each is flattened from
// Bezier curves), and a board draws thousands of identical ones per frame. Each disc
// is rendered once per radius, colours and device pixel ratio, then blitted.
// GUI thread only (a process-wide cache, never shrunk; its keys are few).

#include <QColor>
#include <QPainter>
#include <QPointF>

namespace fovea::instruments::detail {

// A filled disc of `radius` (logical pixels) centred at `centre`, with an optional
// outline of `outline_width` drawn inside the radius.
void draw_disc(QPainter& p, QPointF centre, double radius, const QColor& fill,
               const QColor& outline = Qt::transparent, double outline_width = 0.0);

// While one of these lives, draw_disc draws its ellipses directly, uncached (the naive
// baseline of the benchmark: Instrument::set_static_cache(false)).
bool sprites_uncached();  // true while an UncachedSprites is active (glyphs.h asks too)

class UncachedSprites {
  public:
    explicit UncachedSprites(bool active);
    ~UncachedSprites();
    UncachedSprites(const UncachedSprites&) = delete;
    UncachedSprites& operator=(const UncachedSprites&) = delete;

  private:
    bool previous_;
};

}  // namespace fovea::instruments::detail
