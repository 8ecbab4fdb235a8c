// LED, numeric, icon and text instruments (thesis 7.1, 7.4): small instruments for the
// coarse levels of detail and for discrete values.

#include <cmath>

#include <QPainterPath>

#include "instruments/detail/glyphs.h"
#include "instruments/detail/painters.h"
#include "instruments/detail/sprites.h"
#include "instruments/scale.h"
#include "instruments/style.h"

namespace fovea::instruments::detail {

namespace {

double k_of(QSizeF size, const InstrumentSpec& spec) {
    return text_scale(size, preferred_size(spec));
}

std::string unit_of(const InstrumentSpec& spec) {
    return spec.sources.empty() ? "" : spec.sources[0].unit;
}

// Caption row at the top of numeric, icon and text instruments, leaving the corners to
// the quality symbol and the alarm indicator.
QRectF caption_row(QSizeF size, double k) {
    return QRectF(14 * k, 1, size.width() - 28 * k, px(10, k) + 5);
}

const Interval* interval_of(const std::vector<Interval>& intervals, double v) {
    if (std::isnan(v)) return nullptr;
    for (const Interval& i : intervals)
        if (v < i.below) return &i;
    return nullptr;
}

}  // namespace

// ---- LED ------------------------------------------------------------------------------
// Two states, each with a shape twin: Ok mode shows a check (ok) or an exclamation mark
// on a lit disc (not ok); Value mode a filled disc (on) or an empty ring (off); the
// state is also written out ("OK"/"FAULT", "ON"/"OFF"). With no usable value at all
// (nothing received yet, or every source Bad) and no alarm, the LED knows neither
// state: an empty ring and "--", the quality symbol saying why. A stale or uncertain
// value keeps its state (Collective::ok). An alarm on the group (a stale or
// communication alarm among them) still reads FAULT in its colour.

namespace {
QRectF led_disc(QSizeF size) {
    const double d = std::max(6.0, size.height() - 8);
    return QRectF(5, (size.height() - d) / 2, d, d);
}
}  // namespace

void led_static(QPainter& p, QSizeF size, const InstrumentSpec& spec) {
    const double k = k_of(size, spec);
    const QRectF disc = led_disc(size);
    const QFont& f = style::font(px(10, k));
    const QRectF text(disc.right() + 5, 0, size.width() - disc.right() - 5 - 38 * k, size.height());
    draw_text(p, text, Qt::AlignLeft | Qt::AlignVCenter,
              elided(QString::fromStdString(spec.caption), f, text.width()), f, style::kText);
}

void led_dynamic(QPainter& p, QSizeF size, const Dynamic& d) {
    const double k = k_of(size, d.spec);
    const QRectF disc = led_disc(size);
    const Collective& c = d.collective;
    p.setRenderHint(QPainter::Antialiasing, true);
    QString state;
    QColor state_color = style::kText;
    if (d.spec.options.led == LedMode::Value) {
        const bool on = !std::isnan(c.value) && c.value >= d.spec.options.led_threshold;
        const QColor rim = on ? style::value_color(c.alarm) : style::kScale;
        draw_disc(p, disc.center(), disc.width() / 2 - 1, on ? rim : style::kPanel, rim, 1.6 * k);
        state = on ? "ON" : "OFF";
    } else if (std::isnan(c.value) && c.alarm == models::AlarmPriority::None) {
        draw_disc(p, disc.center(), disc.width() / 2 - 1, style::kPanel, style::kScale, 1.2);
        state = "--";
        state_color = style::kDimText;
    } else {
        const bool ok = c.ok();
        const QColor fill =
            ok ? style::kTrack
               : (c.alarm != models::AlarmPriority::None ? style::alarm_color(c.alarm)
                                                         : style::kValue);
        draw_disc(p, disc.center(), disc.width() / 2 - 1, fill, ok ? style::kScale : fill, 1.2);
        const QRectF m = disc.adjusted(disc.width() * 0.27, disc.height() * 0.27,
                                       -disc.width() * 0.27, -disc.height() * 0.27);
        p.setBrush(Qt::NoBrush);
        if (ok) {
            p.setPen(QPen(style::kText, 1.6 * k, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
            const QPointF pts[3] = {{m.left(), m.center().y()},
                                    {m.center().x() - m.width() * 0.1, m.bottom()},
                                    {m.right(), m.top()}};
            p.drawPolyline(pts, 3);
            state = "OK";
        } else {
            p.setPen(QPen(style::kPanel, 2.0 * k, Qt::SolidLine, Qt::RoundCap));
            p.drawLine(QPointF(m.center().x(), m.top()),
                       QPointF(m.center().x(), m.bottom() - m.height() * 0.3));
            p.drawPoint(QPointF(m.center().x(), m.bottom()));
            state = "FAULT";
            state_color = fill;
        }
    }
    const QFont& f = style::font(px(9, k), true);
    draw_text(p, QRectF(size.width() - 38 * k - 2, 0, 36 * k, size.height()),
              Qt::AlignRight | Qt::AlignVCenter, state, f, state_color);
}

// ---- numeric --------------------------------------------------------------------------

void numeric_static(QPainter& p, QSizeF size, const InstrumentSpec& spec) {
    const double k = k_of(size, spec);
    const QFont& f = style::font(px(10, k));
    const QRectF row = caption_row(size, k);
    draw_text(p, row, Qt::AlignCenter, elided(QString::fromStdString(spec.caption), f, row.width()),
              f, style::kText);
    if (spec.options.base == NumberBase::Decimal) {
        const QFont& uf = style::font(px(9, k));
        draw_text(p,
                  QRectF(size.width() - 30 * k - 3, row.bottom(), 30 * k,
                         size.height() - row.bottom() - 2),
                  Qt::AlignLeft | Qt::AlignVCenter,
                  elided(QString::fromStdString(unit_of(spec)), uf, 30 * k), uf, style::kDimText);
    }
}

void numeric_dynamic(QPainter& p, QSizeF size, const Dynamic& d) {
    const double k = k_of(size, d.spec);
    const Options& o = d.spec.options;
    const QRectF row = caption_row(size, k);
    const bool decimal = o.base == NumberBase::Decimal;
    const QRectF box(4, row.bottom(), size.width() - 8 - (decimal ? 31 * k : 0),
                     size.height() - row.bottom() - 2);
    // Long binary read-outs get a smaller font rather than an ellipsis.
    const QString text =
        QString::fromStdString(format_value(d.collective.value, o.base, o.decimals, o.digits));
    int pixels = px(o.base == NumberBase::Binary ? 12 : 17, k);
    while (pixels > 7 && readout_width(text, style::font(pixels, true)) > box.width()) --pixels;
    p.setOpacity(d.collective.quality.severity == models::Severity::Uncertain ? 0.5 : 1.0);
    draw_readout(p, box, (decimal ? Qt::AlignRight : Qt::AlignHCenter) | Qt::AlignVCenter, text,
                 style::font(pixels, true), style::value_color(d.collective.alarm));
    p.setOpacity(1.0);
}

// ---- icon and text --------------------------------------------------------------------

void interval_static(QPainter& p, QSizeF size, const InstrumentSpec& spec) {
    const double k = k_of(size, spec);
    const QFont& f = style::font(px(10, k));
    const QRectF row = caption_row(size, k);
    draw_text(p, row, Qt::AlignCenter, elided(QString::fromStdString(spec.caption), f, row.width()),
              f, style::kText);
}

void icon_dynamic(QPainter& p, QSizeF size, const Dynamic& d) {
    const double k = k_of(size, d.spec);
    const QRectF row = caption_row(size, k);
    const Interval* in = interval_of(d.spec.options.intervals, d.collective.value);
    const bool has_text = in && !in->text.empty();
    const double text_h = has_text ? px(9, k) + 4 : 0;
    const QRectF area(3, row.bottom() + 1, size.width() - 6,
                      size.height() - row.bottom() - 4 - text_h);
    p.setOpacity(d.collective.quality.severity == models::Severity::Uncertain ? 0.5 : 1.0);
    paint_icon(p, area, in ? in->icon : Icon::None);
    if (!in) {  // a value no interval covers: say so instead of guessing an icon
        draw_text(p, area, Qt::AlignCenter, "?", style::font(px(16, k), true), style::kDimText);
    } else if (has_text) {
        draw_text(p, QRectF(2, area.bottom() + 1, size.width() - 4, text_h), Qt::AlignCenter,
                  QString::fromStdString(in->text), style::font(px(9, k)), style::kText);
    }
    p.setOpacity(1.0);
}

void text_dynamic(QPainter& p, QSizeF size, const Dynamic& d) {
    const double k = k_of(size, d.spec);
    const QRectF row = caption_row(size, k);
    const Interval* in = interval_of(d.spec.options.intervals, d.collective.value);
    const QRectF box(4, row.bottom(), size.width() - 8, size.height() - row.bottom() - 2);
    const QFont& f = style::font(px(13, k), true);
    p.setOpacity(d.collective.quality.severity == models::Severity::Uncertain ? 0.5 : 1.0);
    draw_text(p, box, Qt::AlignCenter, in ? QString::fromStdString(in->text) : QString("?"), f,
              style::value_color(d.collective.alarm));
    p.setOpacity(1.0);
}

// ---- icons ------------------------------------------------------------------------------

void paint_icon(QPainter& p, const QRectF& box, Icon icon) {
    p.save();
    p.setRenderHint(QPainter::Antialiasing, true);
    const double s = std::min(box.width(), box.height());
    const QPointF c = box.center();
    const QRectF sq(c.x() - s / 2, c.y() - s / 2, s, s);
    switch (icon) {
        case Icon::None:
            break;
        case Icon::TrafficOff:
        case Icon::TrafficGreen:
        case Icon::TrafficAmber:
        case Icon::TrafficRed: {
            // Housing with three lamps, red on top, amber in the middle, green below:
            // the position of the lit lamp tells the state without its colour.
            const double w = s * 0.46, h = s * 0.96;
            const QRectF housing(c.x() - w / 2, c.y() - h / 2, w, h);
            p.setPen(QPen(style::kScale, 1));
            p.setBrush(QColor(0x1c, 0x1d, 0x1f));
            p.drawRoundedRect(housing, w * 0.25, w * 0.25);
            const double r = w * 0.33;
            const QColor lit[3] = {style::alarm_color(models::AlarmPriority::High),
                                   style::alarm_color(models::AlarmPriority::Medium),
                                   QColor(0x4c, 0xb8, 0x6c)};
            const int on = icon == Icon::TrafficRed     ? 0
                           : icon == Icon::TrafficAmber ? 1
                           : icon == Icon::TrafficGreen ? 2
                                                        : -1;
            for (int i = 0; i < 3; ++i) {
                const QPointF lc(c.x(), housing.top() + h * (0.19 + 0.31 * i));
                p.setPen(QPen(style::kTrack, 1));
                p.setBrush(i == on ? lit[i] : QColor(0x3a, 0x3c, 0x40));
                p.drawEllipse(lc, r, r);
            }
            break;
        }
        case Icon::Check: {
            p.setPen(QPen(style::kValue, s * 0.1, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
            const QPointF pts[3] = {{sq.left() + s * 0.18, c.y()},
                                    {c.x() - s * 0.08, sq.bottom() - s * 0.22},
                                    {sq.right() - s * 0.15, sq.top() + s * 0.2}};
            p.drawPolyline(pts, 3);
            break;
        }
        case Icon::Cross: {
            p.setPen(QPen(style::kValue, s * 0.1, Qt::SolidLine, Qt::RoundCap));
            const QRectF m = sq.adjusted(s * 0.22, s * 0.22, -s * 0.22, -s * 0.22);
            p.drawLine(m.topLeft(), m.bottomRight());
            p.drawLine(m.topRight(), m.bottomLeft());
            break;
        }
        case Icon::ArrowUp:
        case Icon::ArrowDown: {
            const double dir = icon == Icon::ArrowUp ? -1.0 : 1.0;
            QPainterPath path;
            path.moveTo(c.x(), c.y() + dir * s * 0.38);
            path.lineTo(c.x() + s * 0.3, c.y() + dir * s * 0.02);
            path.lineTo(c.x() + s * 0.1, c.y() + dir * s * 0.02);
            path.lineTo(c.x() + s * 0.1, c.y() - dir * s * 0.36);
            path.lineTo(c.x() - s * 0.1, c.y() - dir * s * 0.36);
            path.lineTo(c.x() - s * 0.1, c.y() + dir * s * 0.02);
            path.lineTo(c.x() - s * 0.3, c.y() + dir * s * 0.02);
            path.closeSubpath();
            p.setPen(Qt::NoPen);
            p.setBrush(style::kValue);
            p.drawPath(path);
            break;
        }
        case Icon::Circle:
            p.setPen(QPen(style::kValue, s * 0.08));
            p.setBrush(Qt::NoBrush);
            p.drawEllipse(c, s * 0.32, s * 0.32);
            break;
    }
    p.restore();
}

}  // namespace fovea::instruments::detail
