// Gauge and multi-gauge (thesis 7.2.1, figure 7.2; 7.2.2, figures 7.3 and 7.4).
// Gauge: a 270-degree dial; history shown as needle tips only, longer and brighter the
// newer (the current value is the full needle). Multi-gauge: one scale, one needle per
// source, each shorter than the one before and drawn on top of it, a bullet on the
// scale per value, actual-value displays on an inner arc at each value's running
// average, never overlapping.

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "instruments/detail/glyphs.h"
#include "instruments/detail/painters.h"
#include "instruments/detail/sprites.h"
#include "instruments/label_layout.h"
#include "instruments/scale.h"
#include "instruments/style.h"

namespace fovea::instruments::detail {

namespace {

struct GaugeGeometry {
    double k;
    QPointF c;
    double r;  // dial radius
    double scale_r() const { return 0.9 * r; }
    double tip_r() const { return 0.84 * r; }
    QPointF at(double angle_deg, double radius) const {
        const double a = angle_deg * std::numbers::pi / 180.0;
        return {c.x() + radius * std::cos(a), c.y() - radius * std::sin(a)};
    }
    // The gap below the centre, between the ends of the sweep.
    QRectF gap_row(double from, double height) const {
        return QRectF(c.x() - 0.75 * r, c.y() + from * r, 1.5 * r, height);
    }
};

GaugeGeometry gauge_geometry(QSizeF size, const InstrumentSpec& spec) {
    GaugeGeometry g;
    g.k = text_scale(size, preferred_size(spec));
    g.c = QPointF(size.width() / 2, size.height() * 0.52);
    g.r = std::max(4.0, std::min(size.width() / 2, size.height() * 0.52) - 3);
    return g;
}

QString readout(double v, const InstrumentSpec& spec, bool with_unit) {
    QString s = QString::fromStdString(format_value(v, NumberBase::Decimal, spec.options.decimals));
    if (with_unit && !spec.sources.empty() && !spec.sources[0].unit.empty())
        s += ' ' + QString::fromStdString(spec.sources[0].unit);
    return s;
}

void paint_needle(QPainter& p, const GaugeGeometry& g, double angle, double length, const QColor& c,
                  double width, Qt::PenStyle style = Qt::SolidLine) {
    if (style != Qt::SolidLine) {
        p.setPen(QPen(c, width, style, Qt::FlatCap));
        p.drawLine(g.at(angle + 180.0, 0.08 * g.r), g.at(angle, length));
        return;
    }
    // A solid needle is a rotated rectangle: filling it costs half of stroking a wide
    // antialiased line (QPainter strokes those through its path stroker).
    p.save();
    p.translate(g.c);
    p.rotate(-angle);
    p.fillRect(QRectF(-0.08 * g.r, -width / 2, length + 0.08 * g.r, width), c);
    p.restore();
}

void paint_hub(QPainter& p, const GaugeGeometry& g) {
    draw_disc(p, g.c, 4 * g.k, style::kScale);
}

void paint_bullet(QPainter& p, const GaugeGeometry& g, double angle, const QColor& c,
                  double radius) {
    draw_disc(p, g.at(angle, g.scale_r()), radius + 0.5, c, style::kPanel, 1.0);
}

}  // namespace

void gauge_static(QPainter& p, QSizeF size, const InstrumentSpec& spec, double lo, double hi) {
    const GaugeGeometry g = gauge_geometry(size, spec);
    const double k = g.k;
    p.setRenderHint(QPainter::Antialiasing, true);
    p.setPen(Qt::NoPen);
    p.setBrush(style::kTrack);
    p.drawEllipse(g.c, g.r, g.r);
    p.setBrush(style::kPanel);
    p.drawEllipse(g.c, g.r - 2 * k, g.r - 2 * k);
    // Scale arc (QPainter angles: 1/16 degree, counter-clockwise from 3 o'clock).
    p.setPen(QPen(style::kScale, 1.2));
    p.setBrush(Qt::NoBrush);
    const double sr = g.scale_r();
    p.drawArc(QRectF(g.c.x() - sr, g.c.y() - sr, 2 * sr, 2 * sr),
              static_cast<int>(kGaugeStartDeg * 16), static_cast<int>(-kGaugeSweepDeg * 16));
    if (spec.options.scale) {
        const auto ticks = nice_ticks(lo, hi, std::clamp(static_cast<int>(g.r / (11 * k)), 3, 11));
        const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
        const QFont& f = style::font(px(9, k));
        for (double t : ticks) {
            const double a = value_to_angle_deg(t, lo, hi);
            p.setPen(QPen(style::kScale, 1.2));
            p.drawLine(g.at(a, sr), g.at(a, sr - 6 * k));
            const QPointF lp = g.at(a, sr - 15 * k);
            draw_text(p, QRectF(lp.x() - 16 * k, lp.y() - 7 * k, 32 * k, 14 * k), Qt::AlignCenter,
                      QString::fromStdString(format_tick(t, step)), f, style::kDimText);
        }
    }
    const QFont& cf = style::font(px(10, k));
    const QString caption = QString::fromStdString(spec.caption);
    if (spec.kind == Kind::MultiGauge) {
        // Caption and a legend of the needles in the gap below the centre.
        const QRectF row = g.gap_row(0.58, px(10, k) + 4);
        draw_text(p, row, Qt::AlignCenter, elided(caption, cf, row.width()), cf, style::kText);
        const QFont& lf = style::font(px(8, k));
        const double n = static_cast<double>(spec.sources.size());
        const QRectF legend =
            g.gap_row(0.58, 1).translated(0, row.height()).adjusted(0, 0, 0, px(8, k) + 4);
        for (std::size_t i = 0; i < spec.sources.size(); ++i) {
            const QRectF cell(legend.left() + legend.width() * static_cast<double>(i) / n,
                              legend.top(), legend.width() / n, legend.height());
            draw_text(p, cell, Qt::AlignCenter,
                      elided(QString::fromStdString(spec.sources[i].label), lf, cell.width()), lf,
                      style::source_color(i));
        }
    } else {
        const QRectF row(g.c.x() - 0.6 * g.r, g.c.y() - 0.42 * g.r, 1.2 * g.r, px(10, k) + 4);
        draw_text(p, row, Qt::AlignCenter, elided(caption, cf, row.width()), cf, style::kText);
        if (!spec.options.actual_value && !spec.sources.empty())
            draw_text(p, g.gap_row(0.55, px(10, k) + 4), Qt::AlignCenter,
                      QString::fromStdString(spec.sources[0].unit), cf, style::kDimText);
    }
}

void gauge_dynamic(QPainter& p, QSizeF size, const Dynamic& d) {
    const GaugeGeometry g = gauge_geometry(size, d.spec);
    const double v = d.collective.value;
    const QColor color = style::value_color(d.collective.alarm);
    p.setRenderHint(QPainter::Antialiasing, true);
    p.setOpacity(d.collective.quality.severity == models::Severity::Uncertain ? 0.5 : 1.0);
    if (!std::isnan(v)) {
        const Options& o = d.spec.options;
        if (o.history_ns > 0 && o.history_marks > 1) {
            const auto hist = history_values(
                d.sources.size() == 1 ? d.sources[0].history : std::span<const models::Sample>{}, v,
                d.now_ns, o.history_ns, o.history_marks);
            const double n = static_cast<double>(hist.size());
            paint_history_marks(p, size, d.history_layer, hist, [&](QPainter& q) {
                for (std::size_t i = hist.size(); i-- > 1;) {
                    if (std::isnan(hist[i])) continue;
                    const double recency = 1.0 - static_cast<double>(i) / n;
                    const double a = value_to_angle_deg(hist[i], d.lo, d.hi);
                    q.setPen(QPen(recency_grey(recency), 2.2 * g.k, Qt::SolidLine, Qt::FlatCap));
                    q.drawLine(g.at(a, g.tip_r() - 0.32 * g.r * recency), g.at(a, g.tip_r()));
                }
            });
        }
        const double a = value_to_angle_deg(v, d.lo, d.hi);
        paint_needle(p, g, a, g.tip_r(), color, 2.4 * g.k);
        if (d.spec.options.scale) paint_bullet(p, g, a, color, 3.4 * g.k);
    }
    paint_hub(p, g);
    p.setOpacity(1.0);
    if (d.spec.options.actual_value) {
        const QFont& f = style::font(px(11, g.k), true);
        const QRectF row = g.gap_row(0.52, px(11, g.k) + 6);
        QString text = readout(v, d.spec, true);
        if (readout_width(text, f) > row.width())
            text = readout(v, d.spec, false);  // the number matters most
        draw_readout(p, row, Qt::AlignCenter, text, f, color);
    }
}

namespace {

// Boxes of w x h centred on a circle of radius r at angles a and a + da are apart when
// max(|dx| / w, |dy| / h) >= 1; locally that is r * da * max(|sin a| / w, |cos a| / h).
// Integrating it gives a coordinate along the arc in which every box has extent 1, so
// the one-dimensional placement applies; a table maps it back to angles.
struct ArcMetric {
    static constexpr int kSteps = 540;
    std::vector<double> s;  // s[i] at angle end + i * (sweep / kSteps), increasing
    double a0, da;
    ArcMetric(double radius, QSizeF box, double a_end, double a_start)
        : s(kSteps + 1, 0.0), a0(a_end), da((a_start - a_end) / kSteps) {
        for (int i = 1; i <= kSteps; ++i) {
            const double a = a0 + (i - 0.5) * da;
            s[i] = s[i - 1] + radius * da *
                                  std::max(std::abs(std::sin(a)) / box.width(),
                                           std::abs(std::cos(a)) / box.height());
        }
    }
    double at(double angle) const {
        const double x = std::clamp((angle - a0) / da, 0.0, static_cast<double>(kSteps));
        const int i = std::min(static_cast<int>(x), kSteps - 1);
        return s[i] + (s[i + 1] - s[i]) * (x - i);
    }
    double angle(double coordinate) const {
        const auto it = std::lower_bound(s.begin(), s.end(), coordinate);
        if (it == s.begin())
            return a0 + (coordinate - s.front()) / std::max(1e-9, s[1] - s[0]) * da;
        if (it == s.end())
            return a0 + kSteps * da +
                   (coordinate - s.back()) / std::max(1e-9, s[kSteps] - s[kSteps - 1]) * da;
        const int i = static_cast<int>(it - s.begin());
        return a0 + (i - 1 + (coordinate - s[i - 1]) / std::max(1e-12, s[i] - s[i - 1])) * da;
    }
};

bool any_overlap(const std::vector<QRectF>& r) {
    for (std::size_t i = 0; i < r.size(); ++i)
        for (std::size_t j = i + 1; j < r.size(); ++j)
            if (r[i].intersects(r[j])) return true;
    return false;
}

}  // namespace

std::vector<QRectF> gauge_display_rects(QSizeF size, std::span<const double> values, double lo,
                                        double hi, QSizeF box) {
    const GaugeGeometry g{1.0, QPointF(size.width() / 2, size.height() * 0.52),
                          std::max(4.0, std::min(size.width() / 2, size.height() * 0.52) - 3)};
    const double radius = 0.5 * g.r;
    const double end = (kGaugeStartDeg - kGaugeSweepDeg) * std::numbers::pi / 180.0;
    const double start = kGaugeStartDeg * std::numbers::pi / 180.0;
    const QSizeF padded = box + QSizeF(2, 2);
    // The table costs hundreds of sin/cos; it depends only on the radius and the box, so
    // keep the few a board uses (GUI thread only).
    static std::vector<std::pair<std::array<double, 3>, ArcMetric>> metrics;
    const std::array<double, 3> key{radius, padded.width(), padded.height()};
    auto found =
        std::find_if(metrics.begin(), metrics.end(), [&](const auto& m) { return m.first == key; });
    if (found == metrics.end()) {
        if (metrics.size() >= 16) metrics.erase(metrics.begin());
        metrics.emplace_back(key, ArcMetric(radius, padded, end, start));
        found = metrics.end() - 1;
    }
    const ArcMetric& metric = found->second;
    std::vector<double> wish(values.size());
    for (std::size_t i = 0; i < values.size(); ++i)
        wish[i] = metric.at(value_to_angle_deg(values[i], lo, hi) * std::numbers::pi / 180.0);
    std::vector<QRectF> out;
    // The metric is exact for small separations; chords are shorter than arcs, so widen
    // the extent until no two boxes touch (two or three rounds at most in practice).
    for (double extent = 1.0; extent < 4.0; extent *= 1.15) {
        const auto placed =
            place_labels(wish, extent, metric.s.front() - extent / 2, metric.s.back() + extent / 2);
        out.clear();
        for (double c : placed) {
            const QPointF p = g.at(metric.angle(c) * 180.0 / std::numbers::pi, radius);
            out.emplace_back(p.x() - box.width() / 2, p.y() - box.height() / 2, box.width(),
                             box.height());
        }
        if (!any_overlap(out)) break;
    }
    return out;
}

void multigauge_dynamic(QPainter& p, QSizeF size, const Dynamic& d) {
    const GaugeGeometry g = gauge_geometry(size, d.spec);
    const std::size_t n = d.sources.size();
    p.setRenderHint(QPainter::Antialiasing, true);
    // Longest needle first: every shorter one lies on top of the longer ones.
    for (std::size_t i = 0; i < n; ++i) {
        const SourceInput& s = d.sources[i];
        if (std::isnan(s.value)) continue;
        const double length =
            g.tip_r() * (1.0 - 0.55 * static_cast<double>(i) / static_cast<double>(n));
        const QColor c = s.alarm == models::AlarmPriority::None ? style::source_color(i)
                                                                : style::alarm_color(s.alarm);
        p.setOpacity(s.quality.severity == models::Severity::Uncertain ? 0.5 : 1.0);
        paint_needle(p, g, value_to_angle_deg(s.value, d.lo, d.hi), length, c, 2.2 * g.k,
                     s.quality.is_bad() ? Qt::DotLine : Qt::SolidLine);
    }
    p.setOpacity(1.0);
    if (d.spec.options.scale)
        for (std::size_t i = 0; i < n; ++i)
            if (!std::isnan(d.sources[i].value))
                paint_bullet(p, g, value_to_angle_deg(d.sources[i].value, d.lo, d.hi),
                             style::source_color(i), 3.0 * g.k);
    paint_hub(p, g);
    if (!d.spec.options.actual_value || n == 0) return;
    const QFont& f = style::font(px(9, g.k), true);
    const QSizeF box(34 * g.k, px(9, g.k) + 5);
    const auto rects = gauge_display_rects(size, d.smoothed, d.lo, d.hi, box);
    for (std::size_t i = 0; i < n; ++i) {
        const SourceInput& s = d.sources[i];
        const QColor edge = s.alarm == models::AlarmPriority::None ? style::source_color(i)
                                                                   : style::alarm_color(s.alarm);
        p.setPen(QPen(edge, 1));
        p.setBrush(style::kPanel);
        p.drawRect(rects[i].adjusted(0.5, 0.5, -0.5, -0.5));
        draw_readout(p, rects[i], Qt::AlignCenter,
                     QString::fromStdString(
                         format_value(s.value, NumberBase::Decimal, d.spec.options.decimals)),
                     f, s.alarm == models::AlarmPriority::None ? style::kValue : edge);
        if (d.display_rects) d.display_rects->push_back(rects[i]);
    }
}

}  // namespace fovea::instruments::detail
