// Trace (thesis 7.4): the temporal evolution of each source as a poly-line in a time vs
// value plot over the history window; a multi-trace has a separate scale per source
// (unlike multi-bars and multi-gauges), each in its source's colour and line style.

#include <algorithm>
#include <cmath>

#include "instruments/detail/glyphs.h"
#include "instruments/detail/painters.h"
#include "instruments/scale.h"
#include "instruments/style.h"

namespace fovea::instruments::detail {

namespace {

struct TraceGeometry {
    double k;
    QRectF caption;
    QRectF plot;
    QRectF legend;
    double axis_w;
    double axis_x(std::size_t i) const { return axis_w * static_cast<double>(i + 1) + 1.5; }
};

TraceGeometry trace_geometry(QSizeF size, const InstrumentSpec& spec) {
    TraceGeometry g;
    g.k = text_scale(size, preferred_size(spec));
    const double k = g.k, w = size.width(), h = size.height();
    const double n = static_cast<double>(std::max<std::size_t>(spec.sources.size(), 1));
    g.caption = QRectF(14 * k, 1, w - 28 * k, px(10, k) + 5);
    const double legend_h = spec.options.actual_value ? (px(9, k) + 4) * std::ceil(n / 2) : 0;
    g.legend = QRectF(4, h - legend_h - 2, w - 8, legend_h);
    g.axis_w = spec.options.scale ? 34 * k : 2;
    const double top = g.caption.bottom() + 5 * k, bottom = g.legend.top() - 4 * k;
    g.plot = QRectF(g.axis_w * n + 3, top, w - g.axis_w * n - 7, std::max(4.0, bottom - top));
    return g;
}

Qt::PenStyle line_style(std::size_t i) {
    static constexpr Qt::PenStyle styles[] = {Qt::SolidLine, Qt::DashLine, Qt::DotLine,
                                              Qt::DashDotLine, Qt::DashDotDotLine};
    return styles[i % std::size(styles)];
}

double y_of(const TraceGeometry& g, double v, const SourceSpec& s) {
    return g.plot.bottom() - value_fraction(v, s.min, s.max) * g.plot.height();
}

}  // namespace

void trace_static(QPainter& p, QSizeF size, const InstrumentSpec& spec) {
    const TraceGeometry g = trace_geometry(size, spec);
    const double k = g.k;
    const QFont& cf = style::font(px(10, k));
    draw_text(p, g.caption, Qt::AlignCenter,
              elided(QString::fromStdString(spec.caption), cf, g.caption.width()), cf,
              style::kText);
    p.fillRect(g.plot, QColor(0x24, 0x26, 0x29));
    // Faint time grid: one line per fifth of the window.
    p.setPen(QPen(style::kTrack, 1));
    for (int i = 1; i < 5; ++i) {
        const double x = std::round(g.plot.left() + g.plot.width() * i / 5.0) + 0.5;
        p.drawLine(QPointF(x, g.plot.top()), QPointF(x, g.plot.bottom()));
    }
    if (!spec.options.scale) return;
    const QFont& f = style::font(px(8, k));
    for (std::size_t i = 0; i < spec.sources.size(); ++i) {
        const SourceSpec& s = spec.sources[i];
        const double x = g.axis_x(i);
        const QColor c = style::source_color(i);
        p.setPen(QPen(c, 1));
        p.drawLine(QPointF(x, g.plot.top()), QPointF(x, g.plot.bottom()));
        const auto ticks =
            nice_ticks(s.min, s.max, std::max(2, static_cast<int>(g.plot.height() / (16 * k))));
        const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
        for (double t : ticks) {
            const double y = y_of(g, t, s);
            p.setPen(QPen(c, 1));
            p.drawLine(QPointF(x - 3 * k, y), QPointF(x, y));
            draw_text(p, QRectF(x - g.axis_w, y - 6 * k, g.axis_w - 4 * k, 12 * k),
                      Qt::AlignRight | Qt::AlignVCenter,
                      QString::fromStdString(format_tick(t, step)), f, c);
        }
    }
}

void trace_dynamic(QPainter& p, QSizeF size, const Dynamic& d) {
    const TraceGeometry g = trace_geometry(size, d.spec);
    const std::int64_t window = std::max<std::int64_t>(d.spec.options.history_ns, 1);
    const std::int64_t t0 = d.now_ns - window;
    const double ns_per_px = static_cast<double>(window) / g.plot.width();
    p.save();
    p.setClipRect(g.plot);
    p.setRenderHint(QPainter::Antialiasing, true);
    for (std::size_t i = 0; i < d.sources.size() && i < d.spec.sources.size(); ++i) {
        const SourceInput& in = d.sources[i];
        const SourceSpec& s = d.spec.sources[i];
        auto first =
            std::lower_bound(in.history.begin(), in.history.end(), t0,
                             [](const models::Sample& a, std::int64_t t) { return a.t_ns < t; });
        if (first != in.history.begin()) --first;  // start the line at the left edge
        // One segment per run of usable samples; dense runs keep the minimum and the
        // maximum of each pixel column, so spikes survive decimation.
        QPolygonF line;
        auto flush = [&] {
            if (line.size() > 1) p.drawPolyline(line);
            line.clear();
        };
        const QColor c = in.alarm == models::AlarmPriority::None ? style::source_color(i)
                                                                 : style::alarm_color(in.alarm);
        p.setPen(QPen(c, 1.4 * g.k, line_style(i), Qt::FlatCap, Qt::RoundJoin));
        struct Column {
            long index = -1;
            double x = 0, first = 0, lo = 0, hi = 0, last = 0;
            int count = 0;
        } col;
        auto emit_column = [&] {
            if (col.count == 0) return;
            line << QPointF(col.x, col.first);
            if (col.count > 1)
                line << QPointF(col.x, col.lo) << QPointF(col.x, col.hi)
                     << QPointF(col.x, col.last);
            col.count = 0;
        };
        for (auto it = first; it != in.history.end() && it->t_ns <= d.now_ns; ++it) {
            if (it->quality.is_bad() || std::isnan(it->value)) {  // a gap, not a made-up line
                emit_column();
                flush();
                continue;
            }
            const double x = g.plot.left() + static_cast<double>(it->t_ns - t0) / ns_per_px;
            const double y = y_of(g, it->value, s);
            const long index = static_cast<long>(std::floor(x));
            if (index != col.index || col.count == 0) {
                emit_column();
                col = {index, x, y, y, y, y, 0};
            }
            col.lo = std::min(col.lo, y);
            col.hi = std::max(col.hi, y);
            col.last = y;
            ++col.count;
        }
        emit_column();
        flush();
    }
    p.restore();
    if (!d.spec.options.actual_value) return;
    const QFont& f = style::font(px(9, g.k));
    const double row_h = px(9, g.k) + 4;
    const double cell_w = g.legend.width() / 2;
    for (std::size_t i = 0; i < d.sources.size() && i < d.spec.sources.size(); ++i) {
        const QRectF cell(g.legend.left() + cell_w * static_cast<double>(i % 2),
                          g.legend.top() + row_h * static_cast<double>(i / 2), cell_w, row_h);
        const QColor c = d.sources[i].alarm == models::AlarmPriority::None
                             ? style::source_color(i)
                             : style::alarm_color(d.sources[i].alarm);
        p.setPen(QPen(c, 1.4 * g.k, line_style(i), Qt::FlatCap));
        p.drawLine(QPointF(cell.left() + 1, cell.center().y()),
                   QPointF(cell.left() + 14 * g.k, cell.center().y()));
        const SourceSpec& s = d.spec.sources[i];
        const QString text = QString::fromStdString(
            s.label + " " +
            format_value(d.sources[i].value, NumberBase::Decimal, d.spec.options.decimals) +
            (s.unit.empty() ? "" : " " + s.unit));
        const QRectF tr = cell.adjusted(17 * g.k, 0, 0, 0);
        draw_readout(p, tr, Qt::AlignLeft | Qt::AlignVCenter, text, f, c);
    }
}

}  // namespace fovea::instruments::detail
