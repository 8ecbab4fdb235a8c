#include "instruments/sdof/detail/tile_painter.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <QFont>
#include <QFontMetrics>
#include <QPainter>
#include <QPainterPath>
#include <QPolygonF>

namespace fovea::instruments::sdof::detail {

namespace {

// The board's context greys (instruments/style.h) and the one abnormal colour a tile
// uses: amber for a value outside its declared range, twinned by a triangle.
const QColor kBackground{0x2a, 0x2c, 0x2f};
const QColor kFrame{0x4a, 0x4d, 0x52};
const QColor kFocusFrame{0xa8, 0xac, 0xb2};
const QColor kTrack{0x33, 0x36, 0x3a};
const QColor kText{0xc4, 0xc7, 0xcb};
const QColor kDimText{0x86, 0x8a, 0x90};
const QColor kValue{0xe6, 0xe8, 0xea};
const QColor kLine{0xa4, 0xa8, 0xae};
const QColor kAmber{0xf0, 0xa0, 0x00};

QFont tile_font(int pixel_size, bool bold) {
    QFont f("DejaVu Sans");
    f.setPixelSize(pixel_size);
    f.setBold(bold);
    f.setHintingPreference(QFont::PreferFullHinting);
    return f;
}

QString value_text(double v) {
    if (std::isnan(v)) return QStringLiteral("--");
    const double a = std::abs(v);
    const int decimals = a >= 1000 ? 0 : a >= 100 ? 1 : a >= 10 ? 1 : 2;
    return QString::number(v, 'f', decimals);
}

struct Range {
    double lo, hi;
};

// The declared range where it is finite, else what the window's data spans.
Range value_range(const SignalTile& tile, std::span<const models::Sample> window) {
    double lo = tile.min, hi = tile.max;
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
        double dlo = INFINITY, dhi = -INFINITY;
        for (const auto& s : window)
            if (std::isfinite(s.value)) dlo = std::min(dlo, s.value), dhi = std::max(dhi, s.value);
        if (!std::isfinite(lo)) lo = dlo;
        if (!std::isfinite(hi)) hi = dhi;
    }
    if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};
    if (hi - lo < 1e-12) return {lo - 1.0, hi + 1.0};
    return {lo, hi};
}

// At most four points per pixel column (first, min, max, last in time order), so a
// 10 ms signal over a minute costs what its width costs; bad samples break the line.
void add_sparkline(QPainterPath& path, std::span<const models::Sample> window, const QRectF& plot,
                   std::int64_t from_ns, std::int64_t span_ns, Range r) {
    const auto x_of = [&](std::int64_t t) {
        return plot.left() +
               plot.width() * static_cast<double>(t - from_ns) / static_cast<double>(span_ns);
    };
    const auto y_of = [&](double v) {
        const double f = std::clamp((v - r.lo) / (r.hi - r.lo), -0.05, 1.05);
        return plot.bottom() - f * plot.height();
    };
    bool pen_down = false;
    std::size_t i = 0;
    while (i < window.size()) {
        const int column = static_cast<int>(std::floor(x_of(window[i].t_ns)));
        std::size_t end = i, lo = i, hi = i;
        bool broken = false;
        for (;
             end < window.size() && static_cast<int>(std::floor(x_of(window[end].t_ns))) == column;
             ++end) {
            if (window[end].quality.is_bad() || !std::isfinite(window[end].value)) {
                broken = true;
                continue;
            }
            if (window[end].value < window[lo].value) lo = end;
            if (window[end].value > window[hi].value) hi = end;
        }
        if (broken || window[i].quality.is_bad()) {
            pen_down = false;
            i = end;
            continue;
        }
        std::size_t order[4] = {i, std::min(lo, hi), std::max(lo, hi), end - 1};
        for (std::size_t k : order) {
            const QPointF p(x_of(window[k].t_ns), y_of(window[k].value));
            if (pen_down)
                path.lineTo(p);
            else
                path.moveTo(p), pen_down = true;
        }
        i = end;
    }
}

void paint_quality(QPainter& p, const QRectF& corner, models::Quality q) {
    if (q.is_good()) return;
    // A shape per severity, never colour alone: a hollow triangle with "?" for
    // uncertain (stale, last usable, out of range), a cross for bad.
    p.setPen(QPen(kText, 1.2));
    p.setBrush(Qt::NoBrush);
    const QRectF r = corner.adjusted(1, 1, -1, -1);
    if (q.is_bad()) {
        p.drawLine(r.topLeft(), r.bottomRight());
        p.drawLine(r.topRight(), r.bottomLeft());
        return;
    }
    QPolygonF tri;
    tri << QPointF(r.center().x(), r.top()) << r.bottomRight() << r.bottomLeft();
    p.drawPolygon(tri);
    p.setFont(tile_font(std::max(6, static_cast<int>(r.height() * 0.7)), true));
    p.drawText(r.adjusted(0, r.height() * 0.2, 0, 0), Qt::AlignCenter, QStringLiteral("?"));
}

// The amber's shape twin: a triangle pointing where the value went, centred at c.
void paint_out_of_range(QPainter& p, QPointF c, double size, bool above) {
    const double h = size / 2;
    QPolygonF tri;
    if (above)
        tri << QPointF(c.x(), c.y() - h) << QPointF(c.x() + h, c.y() + h)
            << QPointF(c.x() - h, c.y() + h);
    else
        tri << QPointF(c.x(), c.y() + h) << QPointF(c.x() + h, c.y() - h)
            << QPointF(c.x() - h, c.y() - h);
    p.setPen(Qt::NoPen);
    p.setBrush(kAmber);
    p.drawPolygon(tri);
}

struct Header {
    int bottom = 0;  // first row below the text
};

// Two rows: the name (the most important text: it gets the full width), then the
// value with its unit, an out-of-range triangle before it and the quality symbol
// at the right end.
Header paint_header(QPainter& p, const SignalTile& tile, std::string_view label, int w, int h,
                    double last, bool above, bool below) {
    const int text_px = std::clamp(h / 7, 8, 13);
    const int pad = std::max(2, text_px / 3);
    const QFont name_font = tile_font(text_px, false), value_font = tile_font(text_px, true);
    const QFontMetrics name_metrics(name_font), value_metrics(value_font);
    const int line = std::max(name_metrics.height(), value_metrics.height());

    const QRect name_rect(pad, pad, w - 2 * pad, line);
    const QString name = QString::fromUtf8(label.data(), static_cast<int>(label.size()));
    p.setFont(name_font);
    p.setPen(kText);
    p.drawText(name_rect, Qt::AlignLeft | Qt::AlignVCenter,
               name_metrics.elidedText(name, Qt::ElideMiddle, name_rect.width()));

    QRect value_rect(pad, pad + line, w - 2 * pad - line, line);
    if (above || below) {
        paint_out_of_range(p, QPointF(pad + line * 0.3, value_rect.center().y() + 0.5), line * 0.5,
                           above);
        value_rect.setLeft(pad + static_cast<int>(line * 0.7));
    }
    QString value = value_text(last);
    if (!tile.unit.empty())
        value += QLatin1Char(' ') +
                 QString::fromUtf8(tile.unit.data(), static_cast<int>(tile.unit.size()));
    p.setFont(value_font);
    p.setPen(above || below ? kAmber : tile.quality.is_good() ? kValue : kDimText);
    p.drawText(value_rect, Qt::AlignLeft | Qt::AlignVCenter,
               value_metrics.elidedText(value, Qt::ElideRight, value_rect.width()));
    const double q = line * 0.75;
    paint_quality(p, QRectF(w - pad - q, value_rect.center().y() - q / 2 + 0.5, q, q),
                  tile.quality);
    return {pad + 2 * line + pad / 2};
}

void paint_plot(QPainter& p, const SignalTile& tile, const OverviewOptions& options,
                const QRectF& plot, double last, bool abnormal) {
    p.setPen(Qt::NoPen);
    p.setBrush(kTrack);
    p.drawRect(plot);
    const std::int64_t span = std::max<std::int64_t>(1, options.window_ns);
    const std::int64_t from = options.now_ns - span;
    std::size_t first = 0;
    while (first < tile.history.size() && tile.history[first].t_ns < from) ++first;
    const auto visible = tile.history.subspan(first);
    const Range range = value_range(tile, visible);
    QPainterPath line;
    add_sparkline(line, visible, plot, from, span, range);
    p.setBrush(Qt::NoBrush);
    p.setPen(QPen(kLine, std::max(1.0, plot.height() / 40.0), Qt::SolidLine, Qt::RoundCap,
                  Qt::RoundJoin));
    p.drawPath(line);
    if (visible.empty() || !std::isfinite(last) || visible.back().quality.is_bad()) return;
    // The newest sample as a dot, amber when out of range.
    const double f = std::clamp((last - range.lo) / (range.hi - range.lo), -0.05, 1.05);
    const double x = plot.left() + plot.width() * static_cast<double>(visible.back().t_ns - from) /
                                       static_cast<double>(span);
    p.setPen(Qt::NoPen);
    p.setBrush(abnormal ? kAmber : kValue);
    p.drawEllipse(QPointF(x, plot.bottom() - f * plot.height()), 2.0, 2.0);
}

}  // namespace

void paint_tile(QImage& image, const SignalTile& tile, const OverviewOptions& options,
                const TileStyle& style) {
    image.fill(kBackground);
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing, true);
    p.setRenderHint(QPainter::TextAntialiasing, true);
    const int w = image.width(), h = image.height();
    p.setPen(QPen(style.relevant ? kFocusFrame : kFrame, 1.0));
    p.setBrush(Qt::NoBrush);
    p.drawRect(QRectF(0.5, 0.5, w - 1.0, h - 1.0));

    const double last = tile.history.empty() ? NAN : tile.history.back().value;
    const bool above = std::isfinite(tile.max) && last > tile.max;
    const bool below = std::isfinite(tile.min) && last < tile.min;
    const Header header = paint_header(p, tile, style.label.empty() ? tile.name : style.label, w, h,
                                       last, above, below);
    const double pad = std::max(2, std::clamp(h / 7, 8, 13) / 3);
    const QRectF plot(pad, header.bottom, w - 2 * pad, h - header.bottom - pad);
    if (plot.height() >= 4 && plot.width() >= 8)
        paint_plot(p, tile, options, plot, last, above || below);
}

}  // namespace fovea::instruments::sdof::detail
