// Bar and multi-bar (thesis 7.2.1, figure 7.1; 7.2.2, figures 7.3 and 7.4).
// Bar: a track left of the scale; the current value as a solid bar, or with history
// encoding as horizontal lines left of the scale whose length and brightness encode
// recency (the newest longest and brightest); a bullet on the scale repeats the value.
// Multi-bar: bars side by side on one scale, a bullet per value, actual-value displays
// that follow their value's running average and never overlap.

#include <cmath>

#include "instruments/detail/glyphs.h"
#include "instruments/detail/painters.h"
#include "instruments/detail/sprites.h"
#include "instruments/label_layout.h"
#include "instruments/scale.h"
#include "instruments/style.h"

namespace fovea::instruments::detail {

namespace {

struct BarGeometry {
    double k;  // text scale
    QRectF caption;
    QRectF track;    // bar or history lines
    QRectF readout;  // bottom row: value and unit
    double scale_x;  // scale line
    double label_x;  // tick labels start
    double y(double v, double lo, double hi) const {
        return track.bottom() - value_fraction(v, lo, hi) * track.height();
    }
};

BarGeometry bar_geometry(QSizeF size, const InstrumentSpec& spec) {
    BarGeometry g;
    g.k = text_scale(size, preferred_size(spec));
    const double w = size.width(), h = size.height(), k = g.k;
    const double row = px(11, k) + 6;
    g.caption = QRectF(14 * k, 1, w - 28 * k, row);
    g.readout = QRectF(3, h - row - 1, w - 6, row);
    const double top = g.caption.bottom() + 5 * k, bottom = g.readout.top() - 5 * k;
    if (spec.options.scale) {
        g.scale_x = std::round(w * 0.5) + 0.5;
        g.track = QRectF(8 * k, top, g.scale_x - 1.5 - 8 * k, bottom - top);
    } else {
        g.track = QRectF(w * 0.28, top, w * 0.44, bottom - top);
        g.scale_x = g.track.right() + 1;
    }
    g.label_x = g.scale_x + 7 * k;
    return g;
}

void paint_scale_vertical(QPainter& p, double x, double label_x, double right, const QRectF& track,
                          double lo, double hi, double k, bool labels_left = false) {
    p.setPen(QPen(style::kScale, 1));
    p.drawLine(QPointF(x, track.top()), QPointF(x, track.bottom()));
    const auto ticks = nice_ticks(lo, hi, std::max(2, static_cast<int>(track.height() / (18 * k))));
    const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
    const QFont& f = style::font(px(9, k));
    for (double t : ticks) {
        const double y = track.bottom() - value_fraction(t, lo, hi) * track.height();
        const double dx = 4 * k * (labels_left ? -1 : 1);
        p.setPen(QPen(style::kScale, 1));
        p.drawLine(QPointF(x, y), QPointF(x + dx, y));
        const QString text = QString::fromStdString(format_tick(t, step));
        if (labels_left)
            draw_text(p, QRectF(0, y - 8 * k, label_x, 16 * k), Qt::AlignRight | Qt::AlignVCenter,
                      text, f, style::kDimText);
        else
            draw_text(p, QRectF(label_x, y - 8 * k, right - label_x, 16 * k),
                      Qt::AlignLeft | Qt::AlignVCenter, text, f, style::kDimText);
    }
}

void paint_caption(QPainter& p, const QRectF& box, const std::string& caption, double k) {
    const QFont& f = style::font(px(11, k));
    draw_text(p, box, Qt::AlignCenter, elided(QString::fromStdString(caption), f, box.width()), f,
              style::kText);
}

QString value_text(double v, const InstrumentSpec& spec, bool with_unit) {
    QString s = QString::fromStdString(format_value(v, NumberBase::Decimal, spec.options.decimals));
    if (with_unit && !spec.sources.empty() && !spec.sources[0].unit.empty())
        s += ' ' + QString::fromStdString(spec.sources[0].unit);
    return s;
}

bool history_on(const Options& o) {
    return o.history_ns > 0 && o.history_marks > 1;
}

}  // namespace

void bar_static(QPainter& p, QSizeF size, const InstrumentSpec& spec, double lo, double hi) {
    const BarGeometry g = bar_geometry(size, spec);
    paint_caption(p, g.caption, spec.caption, g.k);
    p.fillRect(g.track, style::kTrack);
    if (spec.options.scale)
        paint_scale_vertical(p, g.scale_x, g.label_x, size.width() - 2, g.track, lo, hi, g.k);
    if (!spec.options.actual_value && !spec.sources.empty()) {
        const QFont& f = style::font(px(10, g.k));
        draw_text(p, g.readout, Qt::AlignCenter, QString::fromStdString(spec.sources[0].unit), f,
                  style::kDimText);
    }
}

void bar_dynamic(QPainter& p, QSizeF size, const Dynamic& d) {
    const BarGeometry g = bar_geometry(size, d.spec);
    const double v = d.collective.value;
    const QColor color = style::value_color(d.collective.alarm);
    const bool dim = d.collective.quality.severity == models::Severity::Uncertain;
    p.setOpacity(dim ? 0.5 : 1.0);
    if (history_on(d.spec.options) && !std::isnan(v)) {
        // History lines, oldest first so newer ones lie on top.
        const auto hist = history_values(
            d.sources.size() == 1 ? d.sources[0].history : std::span<const models::Sample>{}, v,
            d.now_ns, d.spec.options.history_ns, d.spec.options.history_marks);
        const double n = static_cast<double>(hist.size());
        // Horizontal lines are rectangles: filled, not stroked (several times cheaper).
        auto line = [&](QPainter& q, std::size_t i, const QColor& c, double width) {
            const double recency = 1.0 - static_cast<double>(i) / n;  // 1 for the current value
            const double y = g.y(hist[i], d.lo, d.hi);
            const double len = g.track.width() * recency;
            q.fillRect(QRectF(g.scale_x - 1 - len, std::round(y - width / 2), len,
                              std::max(1.0, std::round(width))),
                       c);
        };
        paint_history_marks(p, size, d.history_layer, hist, [&](QPainter& q) {
            for (std::size_t i = hist.size(); i-- > 1;)  // oldest first, newer ones on top
                if (!std::isnan(hist[i]))
                    line(q, i, recency_grey(1.0 - static_cast<double>(i) / n),
                         std::max(1.0, 1.6 * g.k));
        });
        line(p, 0, color, std::max(2.0, 2.5 * g.k));
    } else if (!std::isnan(v)) {
        const double y = g.y(v, d.lo, d.hi);
        p.fillRect(QRectF(g.track.left(), y, g.track.width(), g.track.bottom() - y),
                   d.collective.alarm == models::AlarmPriority::None ? style::kBarFill : color);
    }
    if (d.spec.options.scale && !std::isnan(v)) {
        draw_disc(p, QPointF(g.scale_x, g.y(v, d.lo, d.hi)), 3.4 * g.k + 0.5, color, style::kPanel,
                  1.0);
    }
    p.setOpacity(1.0);
    if (d.spec.options.actual_value) {
        const QFont& f = style::font(px(11, g.k), true);
        // Without the unit when both do not fit: the number is what must stay legible.
        QString text = value_text(v, d.spec, true);
        if (readout_width(text, f) > g.readout.width()) text = value_text(v, d.spec, false);
        draw_readout(p, g.readout, Qt::AlignCenter, text, f, color);
    }
}

// ---- multi-bar ----------------------------------------------------------------------

namespace {

struct MultiBarGeometry {
    double k;
    QRectF caption;
    QRectF body;  // vertical extent of the scale and bars
    double scale_x;
    double bars_left;
    double pitch;  // bar width + gap
    double bar_w;
    QRectF displays;  // column of actual-value displays
    QRectF names;     // source labels under the bars
    double y(double v, double lo, double hi) const {
        return body.bottom() - value_fraction(v, lo, hi) * body.height();
    }
    QRectF bar(std::size_t i) const {
        return QRectF(bars_left + pitch * static_cast<double>(i), body.top(), bar_w, body.height());
    }
};

MultiBarGeometry multibar_geometry(QSizeF size, const InstrumentSpec& spec) {
    MultiBarGeometry g;
    g.k = text_scale(size, preferred_size(spec));
    const double w = size.width(), h = size.height(), k = g.k;
    const double n = static_cast<double>(std::max<std::size_t>(spec.sources.size(), 1));
    const double row = px(11, k) + 6;
    g.caption = QRectF(14 * k, 1, w - 28 * k, row);
    const double names_h = px(9, k) + 4;
    const double top = g.caption.bottom() + 6 * k, bottom = h - names_h - 4 * k;
    g.body = QRectF(0, top, w, bottom - top);
    const double labels_w = spec.options.scale ? 28 * k : 4 * k;
    const double displays_w = spec.options.actual_value ? 44 * k : 0;
    g.scale_x = std::round(labels_w + 5 * k) + 0.5;
    g.bars_left = g.scale_x + 5 * k;
    const double bars_w = w - displays_w - 4 * k - g.bars_left;
    g.pitch = bars_w / n;
    g.bar_w = g.pitch * 0.66;
    g.displays = QRectF(w - displays_w - 2, top, displays_w, bottom - top);
    g.names = QRectF(g.bars_left, bottom + 2, bars_w, names_h);
    return g;
}

}  // namespace

void multibar_static(QPainter& p, QSizeF size, const InstrumentSpec& spec, double lo, double hi) {
    const MultiBarGeometry g = multibar_geometry(size, spec);
    paint_caption(p, g.caption,
                  spec.caption + (spec.sources.empty() || spec.sources[0].unit.empty()
                                      ? ""
                                      : " [" + spec.sources[0].unit + "]"),
                  g.k);
    if (spec.options.scale) {
        const QRectF track(0, g.body.top(), 1, g.body.height());
        paint_scale_vertical(p, g.scale_x, g.scale_x - 6 * g.k, 0, track, lo, hi, g.k, true);
    }
    const QFont& f = style::font(px(9, g.k));
    for (std::size_t i = 0; i < spec.sources.size(); ++i) {
        const QRectF b = g.bar(i);
        p.fillRect(b, style::kTrack);
        const QRectF name(b.center().x() - g.pitch / 2, g.names.top(), g.pitch, g.names.height());
        draw_text(p, name, Qt::AlignCenter,
                  elided(QString::fromStdString(spec.sources[i].label), f, g.pitch), f,
                  style::source_color(i));
    }
}

void multibar_dynamic(QPainter& p, QSizeF size, const Dynamic& d) {
    const MultiBarGeometry g = multibar_geometry(size, d.spec);
    const std::size_t n = d.sources.size();
    for (std::size_t i = 0; i < n; ++i) {
        const SourceInput& s = d.sources[i];
        if (std::isnan(s.value)) continue;
        const QRectF b = g.bar(i);
        const double y = g.y(s.value, d.lo, d.hi);
        p.setOpacity(s.quality.severity == models::Severity::Uncertain ? 0.5 : 1.0);
        p.fillRect(QRectF(b.left(), y, b.width(), b.bottom() - y),
                   s.alarm == models::AlarmPriority::None ? style::source_color(i)
                                                          : style::alarm_color(s.alarm));
        p.setOpacity(1.0);
        if (s.quality.is_bad()) paint_bad_hatch(p, b, 4 * g.k);
        if (s.alarm != models::AlarmPriority::None)
            style::paint_alarm_symbol(p, QPointF(b.center().x(), b.top() - 4 * g.k), 7 * g.k,
                                      s.alarm, !s.unacknowledged || d.flash_on);
    }
    if (d.spec.options.scale) {
        for (std::size_t i = 0; i < n; ++i) {
            if (std::isnan(d.sources[i].value)) continue;
            draw_disc(p, QPointF(g.scale_x, g.y(d.sources[i].value, d.lo, d.hi)), 3.0 * g.k + 0.5,
                      style::source_color(i), style::kPanel, 1.0);
        }
    }
    if (!d.spec.options.actual_value || n == 0) return;
    // Actual-value displays at the running average of their value, never overlapping.
    const QFont& f = style::font(px(9, g.k), true);
    const double box_h = px(9, g.k) + 5;
    std::vector<double> wish(n);
    for (std::size_t i = 0; i < n; ++i) wish[i] = g.y(d.smoothed[i], d.lo, d.hi);
    const auto centres = place_labels(wish, box_h + 1, g.displays.top() - box_h / 2,
                                      g.displays.bottom() + box_h / 2);
    for (std::size_t i = 0; i < n; ++i) {
        const SourceInput& s = d.sources[i];
        const QRectF box(g.displays.left(), centres[i] - box_h / 2, g.displays.width(), box_h);
        const QColor edge = s.alarm == models::AlarmPriority::None ? style::source_color(i)
                                                                   : style::alarm_color(s.alarm);
        p.setPen(QPen(edge, 1));
        p.drawLine(QPointF(box.left() - 4 * g.k, wish[i]), QPointF(box.left(), box.center().y()));
        p.setBrush(style::kPanel);
        p.drawRect(box.adjusted(0.5, 0.5, -0.5, -0.5));
        draw_readout(p, box, Qt::AlignCenter,
                     QString::fromStdString(
                         format_value(s.value, NumberBase::Decimal, d.spec.options.decimals)),
                     f, s.alarm == models::AlarmPriority::None ? style::kValue : edge);
        if (d.display_rects) d.display_rects->push_back(box);
    }
}

}  // namespace fovea::instruments::detail
