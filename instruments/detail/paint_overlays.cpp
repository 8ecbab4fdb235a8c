// Cues drawn over every kind. ISA-101: colour only for abnormal, and never colour
// alone: alarm priorities differ in shape and number, quality in symbol, the
// valid-range warning is a sign with a message (thesis 7.4).

#include <algorithm>
#include <cmath>

#include <QFontMetricsF>
#include <QPainterPath>

#include "instruments/detail/painters.h"
#include "instruments/style.h"

namespace fovea::instruments::detail {

void paint_quality_symbol(QPainter& p, QPointF c, double size, models::Quality q) {
    if (q.is_good()) return;
    p.save();
    p.setRenderHint(QPainter::Antialiasing, true);
    const double h = size / 2;
    if (q.is_bad()) {  // a crossed box
        const QRectF box(c.x() - h, c.y() - h, size, size);
        p.setPen(QPen(style::kValue, 1.2));
        p.setBrush(QColor(0x10, 0x10, 0x10));
        p.drawRect(box);
        const QRectF m = box.adjusted(size * 0.22, size * 0.22, -size * 0.22, -size * 0.22);
        p.setPen(QPen(style::kValue, std::max(1.2, size * 0.12), Qt::SolidLine, Qt::RoundCap));
        p.drawLine(m.topLeft(), m.bottomRight());
        p.drawLine(m.topRight(), m.bottomLeft());
    } else if (q.reason == models::QualityReason::Stale) {  // a clock: the value is old
        p.setPen(QPen(style::kValue, 1.2));
        p.setBrush(QColor(0x10, 0x10, 0x10));
        p.drawEllipse(c, h, h);
        p.setPen(QPen(style::kValue, std::max(1.1, size * 0.1), Qt::SolidLine, Qt::RoundCap));
        p.drawLine(c, QPointF(c.x(), c.y() - h * 0.65));
        p.drawLine(c, QPointF(c.x() + h * 0.5, c.y()));
    } else {  // other uncertain values: a question mark
        p.setPen(QPen(style::kValue, 1.2));
        p.setBrush(QColor(0x10, 0x10, 0x10));
        p.drawEllipse(c, h, h);
        draw_text(p, QRectF(c.x() - h, c.y() - h, size, size), Qt::AlignCenter, "?",
                  style::font(std::max(7, static_cast<int>(size * 0.75)), true), style::kValue);
    }
    p.restore();
}

void paint_bad_hatch(QPainter& p, const QRectF& area, double spacing) {
    p.save();
    p.setClipRect(area);
    p.setRenderHint(QPainter::Antialiasing, false);
    QColor c = style::kValue;
    c.setAlpha(110);
    p.setPen(QPen(c, 1));
    const double step = std::max(3.0, spacing);
    for (double x = area.left() - area.height(); x < area.right(); x += step)
        p.drawLine(QPointF(x, area.bottom()), QPointF(x + area.height(), area.top()));
    p.restore();
}

void paint_overlays(QPainter& p, QSizeF size, const Dynamic& d, const std::string& range_text) {
    const double k = text_scale(size, preferred_size(d.spec));
    const double s = std::clamp(11.0 * k, 9.0, 24.0);
    const Collective& c = d.collective;
    const bool single_value = d.spec.kind != Kind::MultiBar && d.spec.kind != Kind::MultiGauge &&
                              d.spec.kind != Kind::Trace;
    // Bad and nothing usable left: hatch the whole instrument, so no value is read off it.
    if (single_value && c.quality.is_bad() && std::isnan(c.value))
        paint_bad_hatch(p, QRectF(QPointF(1, 1), size - QSizeF(2, 2)), 5 * k);
    const bool led = d.spec.kind == Kind::Led;
    const QPointF quality_at = led ? QPointF(5 + (size.height() - 8) / 2, size.height() / 2)
                                   : QPointF(2 + s / 2, 2 + s / 2);
    paint_quality_symbol(p, quality_at, led ? std::min(s, size.height() - 8) : s, c.quality);
    if (!led)
        style::paint_alarm_symbol(p, QPointF(size.width() - 2 - s / 2, 2 + s / 2), s, c.alarm,
                                  !c.unacknowledged || d.flash_on);
    if (range_text.empty()) return;
    // Valid-range warning: a sign, and the message along the bottom where there is room.
    auto sign = [&](QPointF at) {
        p.save();
        p.setRenderHint(QPainter::Antialiasing, true);
        QPainterPath t;
        t.moveTo(at.x(), at.y() - s / 2);
        t.lineTo(at.x() + s / 2, at.y() + s / 2 * 0.8);
        t.lineTo(at.x() - s / 2, at.y() + s / 2 * 0.8);
        t.closeSubpath();
        p.setPen(QPen(QColor(0x10, 0x10, 0x10), 1));
        p.setBrush(style::kWarning);
        p.drawPath(t);
        draw_text(p, QRectF(at.x() - s / 2, at.y() - s / 2 + s * 0.12, s, s), Qt::AlignCenter, "!",
                  style::font(std::max(7, static_cast<int>(s * 0.7)), true),
                  QColor(0x10, 0x10, 0x10));
        p.restore();
    };
    if (size.height() >= 80) {
        // The message wraps over up to a third of the instrument; only then is it elided.
        const QFont& f = style::font(px(9, k));
        const QString message = QString::fromStdString(range_text);
        const double text_w = size.width() - s - 10;
        const double line_h = QFontMetricsF(f).lineSpacing();
        const int lines =
            std::clamp(static_cast<int>(QFontMetricsF(f)
                                                .boundingRect(QRectF(0, 0, text_w, 1000),
                                                              Qt::TextWordWrap, message)
                                                .height() /
                                            line_h +
                                        0.5),
                       1, std::max(1, static_cast<int>(size.height() / 3 / line_h)));
        const double band_h = std::max(s, lines * line_h) + 4;
        const QRectF band(1, size.height() - band_h - 1, size.width() - 2, band_h);
        p.fillRect(band, QColor(0x14, 0x15, 0x17, 235));
        sign(QPointF(band.left() + 2 + s / 2, band.top() + 2 + s / 2));
        const QRectF text = band.adjusted(s + 6, 2, -2, -2);
        QString shown = message;
        if (QFontMetricsF(f)
                .boundingRect(QRectF(0, 0, text_w, 1000), Qt::TextWordWrap, message)
                .height() > lines * line_h + 1)
            shown = QFontMetricsF(f).elidedText(message, Qt::ElideRight, text_w * lines * 0.9);
        draw_text(p, text, Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap, shown, f,
                  style::kWarning);
    } else if (led) {
        sign(QPointF(size.width() - 40 * k - s / 2, size.height() / 2));
    } else {
        sign(QPointF(2 + s / 2, size.height() - 2 - s / 2));
    }
}

}  // namespace fovea::instruments::detail

namespace fovea::instruments {

// Here rather than in style.cpp: it draws its number with the glyph cache.
void style::paint_alarm_symbol(QPainter& p, QPointF c, double size, models::AlarmPriority priority,
                               bool solid) {
    if (priority == models::AlarmPriority::None) return;
    p.save();
    p.setRenderHint(QPainter::Antialiasing, true);
    const double h = size / 2;
    QPainterPath shape;
    const char* number = "";
    switch (priority) {
        case models::AlarmPriority::Critical:  // diamond
            shape.moveTo(c.x(), c.y() - h);
            shape.lineTo(c.x() + h, c.y());
            shape.lineTo(c.x(), c.y() + h);
            shape.lineTo(c.x() - h, c.y());
            shape.closeSubpath();
            number = "1";
            break;
        case models::AlarmPriority::High:  // square
            shape.addRect(QRectF(c.x() - h * 0.82, c.y() - h * 0.82, h * 1.64, h * 1.64));
            number = "2";
            break;
        case models::AlarmPriority::Medium:  // triangle pointing down
            shape.moveTo(c.x() - h, c.y() - h * 0.8);
            shape.lineTo(c.x() + h, c.y() - h * 0.8);
            shape.lineTo(c.x(), c.y() + h);
            shape.closeSubpath();
            number = "3";
            break;
        case models::AlarmPriority::Low:  // circle
            shape.addEllipse(c, h * 0.9, h * 0.9);
            number = "4";
            break;
        case models::AlarmPriority::None:
            break;
    }
    const QColor color = style::alarm_color(priority);
    p.setPen(QPen(solid ? QColor(0x10, 0x10, 0x10) : color, 1.2));
    p.setBrush(solid ? QBrush(color) : QBrush(style::kPanel));
    p.drawPath(shape);
    const QFont& f = style::font(std::max(7, static_cast<int>(size * 0.62)), true);
    const double dy = priority == models::AlarmPriority::Medium ? -h * 0.22 : 0.0;
    detail::draw_text(p, QRectF(c.x() - h, c.y() - h + dy, size, size), Qt::AlignCenter, number, f,
                      solid ? QColor(0x10, 0x10, 0x10) : color);
    p.restore();
}

}  // namespace fovea::instruments
