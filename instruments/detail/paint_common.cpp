// Dispatch to the per-kind painters, and what all kinds share: the collective value,
// text scaling, the panel, history sampling.

#include <algorithm>
#include <bit>
#include <cmath>

#include <QFontMetricsF>

#include "instruments/detail/painters.h"
#include "instruments/style.h"

namespace fovea::instruments::detail {

Collective collect(std::span<const SourceInput> sources, const ValidRange& valid) {
    Collective c;
    double sum = 0.0;
    int usable = 0;
    for (const SourceInput& s : sources) {
        if (static_cast<int>(s.quality.severity) > static_cast<int>(c.quality.severity))
            c.quality = s.quality;
        if (static_cast<int>(s.alarm) > static_cast<int>(c.alarm)) c.alarm = s.alarm;
        c.unacknowledged =
            c.unacknowledged || (s.unacknowledged && s.alarm != models::AlarmPriority::None);
        if (s.quality.is_bad() || std::isnan(s.value)) continue;
        sum += s.value;
        ++usable;
        if (!valid.contains(s.value)) c.in_valid_range = false;
    }
    c.value = usable > 0 ? sum / usable : std::numeric_limits<double>::quiet_NaN();
    if (sources.empty())
        c.quality = models::Quality::bad(models::QualityReason::ConfigurationError);
    return c;
}

double text_scale(QSizeF size, QSizeF preferred) {
    const double k = std::min(size.width() / preferred.width(), size.height() / preferred.height());
    return std::clamp(k, 0.55, 3.0);
}

int px(double base, double scale) {
    return std::max(7, static_cast<int>(std::lround(base * scale)));
}

QSizeF preferred_size(const InstrumentSpec& spec) {
    const double n = static_cast<double>(std::max<std::size_t>(spec.sources.size(), 1));
    switch (spec.kind) {
        case Kind::Led:
            return {130, 26};
        case Kind::Numeric:
            return {110, 48};
        case Kind::Bar:
            return {76, 190};
        case Kind::Gauge:
            return {150, 150};
        case Kind::Icon:
            return {64, 84};
        case Kind::Text:
            return {110, 44};
        case Kind::Trace:
            return {180 + 36 * n, 140};
        case Kind::MultiBar:
            return {88 + 18 * n, 190};
        case Kind::MultiGauge:
            return {180, 180};
    }
    return {100, 50};
}

void draw_text(QPainter& p, const QRectF& box, int flags, const QString& text, const QFont& font,
               const QColor& c) {
    p.setFont(font);
    p.setPen(c);
    if (flags & Qt::TextWordWrap) {
        p.drawText(box, flags, text);
        return;
    }
    // One line: place the baseline ourselves and draw at a point, which skips the
    // general text layout of drawText(rect, flags) (several times slower per call);
    // text wider than the box is elided.
    const QFontMetricsF& m = style::metrics(font);
    QString shown = text;
    double w = m.horizontalAdvance(text);
    if (w > box.width() + 0.5) {
        shown = m.elidedText(text, Qt::ElideRight, box.width());
        w = m.horizontalAdvance(shown);
    }
    double x = box.left();
    if (flags & Qt::AlignRight)
        x = box.right() - w;
    else if (flags & Qt::AlignHCenter)
        x = box.center().x() - w / 2;
    double y = box.top() + m.ascent();
    if (flags & Qt::AlignBottom)
        y = box.bottom() - m.descent();
    else if (flags & Qt::AlignVCenter)
        y = box.center().y() + (m.ascent() - m.descent()) / 2;
    p.drawText(QPointF(x, y), shown);
}

QString elided(const QString& text, const QFont& font, double width) {
    const QFontMetricsF& m = style::metrics(font);
    return m.horizontalAdvance(text) <= width + 0.5 ? text
                                                    : m.elidedText(text, Qt::ElideRight, width);
}

QColor recency_grey(double recency) {
    const double r = std::clamp(recency, 0.0, 1.0);
    const double level = 0x50 + (0xe6 - 0x50) * r;  // from a dark grey to the value's white
    return QColor(static_cast<int>(level), static_cast<int>(level + 2 * r),
                  static_cast<int>(level + 4 * r), static_cast<int>(255 * (0.35 + 0.65 * r)));
}

void paint_panel(QPainter& p, QSizeF size, const QImage& background) {
    const QRectF r(QPointF(0, 0), size);
    p.fillRect(r, style::kPanel);
    if (!background.isNull()) {
        // Fit inside, keep the aspect ratio, muted so it stays context (thesis 7.4,
        // figure 7.10: a thermometer behind a bar, a dial behind a gauge).
        QSizeF s = background.size();
        s.scale(r.size() - QSizeF(4, 4), Qt::KeepAspectRatio);
        const QRectF target(
            QPointF(r.center().x() - s.width() / 2, r.center().y() - s.height() / 2), s);
        p.save();
        p.setOpacity(0.55);
        p.drawImage(target, background);
        p.restore();
    }
    p.setPen(QPen(style::kFrame, 1));
    p.setBrush(Qt::NoBrush);
    p.drawRect(r.adjusted(0.5, 0.5, -0.5, -0.5));
}

void paint_static(QPainter& p, QSizeF size, const InstrumentSpec& spec, double lo, double hi) {
    switch (spec.kind) {
        case Kind::Led:
            led_static(p, size, spec);
            break;
        case Kind::Numeric:
            numeric_static(p, size, spec);
            break;
        case Kind::Bar:
            bar_static(p, size, spec, lo, hi);
            break;
        case Kind::Gauge:
        case Kind::MultiGauge:
            gauge_static(p, size, spec, lo, hi);
            break;
        case Kind::Icon:
        case Kind::Text:
            interval_static(p, size, spec);
            break;
        case Kind::Trace:
            trace_static(p, size, spec);
            break;
        case Kind::MultiBar:
            multibar_static(p, size, spec, lo, hi);
            break;
    }
}

void paint_dynamic(QPainter& p, QSizeF size, const Dynamic& d) {
    switch (d.spec.kind) {
        case Kind::Led:
            led_dynamic(p, size, d);
            break;
        case Kind::Numeric:
            numeric_dynamic(p, size, d);
            break;
        case Kind::Bar:
            bar_dynamic(p, size, d);
            break;
        case Kind::Gauge:
            gauge_dynamic(p, size, d);
            break;
        case Kind::MultiGauge:
            multigauge_dynamic(p, size, d);
            break;
        case Kind::Icon:
            icon_dynamic(p, size, d);
            break;
        case Kind::Text:
            text_dynamic(p, size, d);
            break;
        case Kind::Trace:
            trace_dynamic(p, size, d);
            break;
        case Kind::MultiBar:
            multibar_dynamic(p, size, d);
            break;
    }
}

void paint_history_marks(QPainter& p, QSizeF size, LayerCache* cache, std::span<const double> hist,
                         const std::function<void(QPainter&)>& draw) {
    if (!cache || p.transform().type() > QTransform::TxTranslate) {
        draw(p);
        return;
    }
    const qreal dpr = p.device() ? p.device()->devicePixelRatioF() : 1.0;
    std::uint64_t key = 1469598103934665603ull;
    auto add = [&](std::uint64_t v) { key = (key ^ v) * 1099511628211ull; };
    add(static_cast<std::uint64_t>(std::lround(size.width() * 64)));
    add(static_cast<std::uint64_t>(std::lround(size.height() * 64)));
    add(static_cast<std::uint64_t>(std::lround(dpr * 64)));
    for (std::size_t i = 1; i < hist.size(); ++i) add(std::bit_cast<std::uint64_t>(hist[i]));
    if (key != cache->key || cache->image.isNull()) {
        cache->key = key;
        cache->image = QImage(static_cast<int>(std::ceil(size.width() * dpr)),
                              static_cast<int>(std::ceil(size.height() * dpr)),
                              QImage::Format_ARGB32_Premultiplied);
        cache->image.setDevicePixelRatio(dpr);
        cache->image.fill(Qt::transparent);
        QPainter ip(&cache->image);
        ip.setRenderHints(p.renderHints());  // the same pixels as drawing directly
        draw(ip);
    }
    p.drawImage(QPointF(0, 0), cache->image);
}

std::int64_t history_step_index(std::int64_t now_ns, std::int64_t window_ns, int marks) {
    const std::int64_t step = std::max<std::int64_t>(1, window_ns / std::max(marks, 1));
    return now_ns >= 0 ? now_ns / step : (now_ns - step + 1) / step;
}

std::vector<double> history_values(std::span<const models::Sample> history, double current,
                                   std::int64_t now_ns, std::int64_t window_ns, int marks) {
    std::vector<double> out(static_cast<std::size_t>(std::max(marks, 1)),
                            std::numeric_limits<double>::quiet_NaN());
    out[0] = current;
    const std::int64_t step = std::max<std::int64_t>(1, window_ns / std::max(marks, 1));
    const std::int64_t grid = history_step_index(now_ns, window_ns, marks) * step;
    for (std::size_t k = 1; k < out.size(); ++k) {
        const std::int64_t t = grid - static_cast<std::int64_t>(k - 1) * step;
        // The last sample at or before t (history is oldest first).
        auto it = std::upper_bound(
            history.begin(), history.end(), t,
            [](std::int64_t time, const models::Sample& s) { return time < s.t_ns; });
        if (it == history.begin()) break;  // older than the history: leave NaN
        const models::Sample& s = *(it - 1);
        if (!s.quality.is_bad()) out[k] = s.value;
    }
    return out;
}

}  // namespace fovea::instruments::detail
