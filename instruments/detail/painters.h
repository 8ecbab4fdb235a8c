#pragma once
// The per-kind painters behind Instrument. Everything draws in local logical
// coordinates, (0, 0) to size; static parts go into the cached layer, dynamic parts
// over it every frame. GUI thread only.

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <QImage>
#include <QPainter>
#include <QRectF>
#include <QSizeF>

#include "instruments/detail/layer_cache.h"
#include "instruments/frame.h"
#include "instruments/spec.h"

namespace fovea::instruments::detail {

// The collective value of a frame's sources (thesis 7.2.3: the numeric level shows the
// mean of redundant sensors, the LED their collective state).
struct Collective {
    double value = 0.0;       // mean of the usable (not Bad) values; NaN when none
    models::Quality quality;  // the worst
    models::AlarmPriority alarm = models::AlarmPriority::None;  // the highest
    bool unacknowledged = false;
    bool in_valid_range = true;  // every usable value inside
    // No alarm, every usable value inside, and no source Bad. An uncertain or stale value
    // keeps the state it shows (the quality symbol marks it): a data problem is not a
    // process fault, and a stale but normal reading must not read FAULT.
    bool ok() const {
        return !quality.is_bad() && alarm == models::AlarmPriority::None && in_valid_range;
    }
};
Collective collect(std::span<const SourceInput> sources, const ValidRange& valid);

// What the dynamic painters read.
struct Dynamic {
    const InstrumentSpec& spec;
    double lo, hi;  // common scale range
    std::span<const SourceInput> sources;
    const Collective& collective;
    std::span<const double> smoothed;  // running average per source
    std::int64_t now_ns;
    bool flash_on;                       // unacknowledged cues are drawn solid in this phase
    std::vector<QRectF>* display_rects;  // out: actual-value displays drawn (multi-instruments)
    LayerCache* history_layer;           // null: draw history marks directly (the naive baseline)
};

// Draws the history marks hist[1..] with `draw` through `cache` (see LayerCache).
void paint_history_marks(QPainter& p, QSizeF size, LayerCache* cache, std::span<const double> hist,
                         const std::function<void(QPainter&)>& draw);

// Text scale of an instrument drawn at `size` relative to its preferred size.
double text_scale(QSizeF size, QSizeF preferred);
int px(double base, double scale);  // a font pixel size, at least 7

QSizeF preferred_size(const InstrumentSpec& spec);

// Panel, border, background image and caption common to all kinds.
void paint_panel(QPainter& p, QSizeF size, const QImage& background);

void paint_static(QPainter& p, QSizeF size, const InstrumentSpec& spec, double lo, double hi);
void paint_dynamic(QPainter& p, QSizeF size, const Dynamic& d);

// Per kind (paint_bar.cpp, paint_gauge.cpp, paint_simple.cpp, paint_trace.cpp).
void bar_static(QPainter& p, QSizeF size, const InstrumentSpec& spec, double lo, double hi);
void bar_dynamic(QPainter& p, QSizeF size, const Dynamic& d);
void multibar_static(QPainter& p, QSizeF size, const InstrumentSpec& spec, double lo, double hi);
void multibar_dynamic(QPainter& p, QSizeF size, const Dynamic& d);
void gauge_static(QPainter& p, QSizeF size, const InstrumentSpec& spec, double lo, double hi);
void gauge_dynamic(QPainter& p, QSizeF size, const Dynamic& d);
void multigauge_dynamic(QPainter& p, QSizeF size, const Dynamic& d);
void led_static(QPainter& p, QSizeF size, const InstrumentSpec& spec);
void led_dynamic(QPainter& p, QSizeF size, const Dynamic& d);
void numeric_static(QPainter& p, QSizeF size, const InstrumentSpec& spec);
void numeric_dynamic(QPainter& p, QSizeF size, const Dynamic& d);
void interval_static(QPainter& p, QSizeF size, const InstrumentSpec& spec);  // icon and text
void icon_dynamic(QPainter& p, QSizeF size, const Dynamic& d);
void text_dynamic(QPainter& p, QSizeF size, const Dynamic& d);
void trace_static(QPainter& p, QSizeF size, const InstrumentSpec& spec);
void trace_dynamic(QPainter& p, QSizeF size, const Dynamic& d);

// Cues drawn over every kind (paint_overlays.cpp): alarm indicator (a shape per
// priority with its number, flashing while unacknowledged), quality symbol (clock for
// stale, "?" for other uncertain, a crossed box and hatching for bad), valid-range
// warning sign with its message.
void paint_quality_symbol(QPainter& p, QPointF centre, double size, models::Quality q);
void paint_bad_hatch(QPainter& p, const QRectF& area, double spacing);
void paint_icon(QPainter& p, const QRectF& box, Icon icon);
void paint_overlays(QPainter& p, QSizeF size, const Dynamic& d, const std::string& range_text);

// History encoding (thesis 7.2.1): the values at `marks` grid times ending at `now`
// (k = 0 is the current value, k = marks - 1 the oldest), sampled as the last sample at
// or before each time, NaN where the history has none. Grid times are multiples of
// window / marks, so the marks move only when a step boundary passes.
std::vector<double> history_values(std::span<const models::Sample> history, double current,
                                   std::int64_t now_ns, std::int64_t window_ns, int marks);
std::int64_t history_step_index(std::int64_t now_ns, std::int64_t window_ns, int marks);

// Shared drawing helpers.
void draw_text(QPainter& p, const QRectF& box, int flags, const QString& text, const QFont& font,
               const QColor& c);
QString elided(const QString& text, const QFont& font, double width);
// History marks: brighter and more opaque the more recent (recency 1: now, 0: oldest).
QColor recency_grey(double recency);
// Actual-value displays of the gauge's sources placed along an arc without overlap.
std::vector<QRectF> gauge_display_rects(QSizeF size, std::span<const double> values, double lo,
                                        double hi, QSizeF box);

}  // namespace fovea::instruments::detail
