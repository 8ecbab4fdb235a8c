#include "instruments/explore/panel/plot_labels.h"

#include <QFont>
#include <QPainterPath>
#include <cmath>

#include <fmt/format.h>

namespace fovea::instruments::explore {

namespace {

QColor qcolor(Rgb c) {
    return QColor(c.r, c.g, c.b);
}

// The cursor's colour: white, so that it stands out of grey context and blue focus
// alike without looking like an alarm (ISA-101 keeps colour for abnormal states).
const QColor kCursor(255, 255, 255);

}  // namespace

std::string value_text(double v) {
    if (!std::isfinite(v)) return "-";
    return fmt::format("{:.4g}", v);
}

QImage to_qimage(const Image& image) {
    return QImage(image.rgba.data(), image.width, image.height, image.width * 4,
                  QImage::Format_RGBA8888)
        .copy();
}

void paint_plot_labels(QPainter& p, const PlotGeometry& g, const ItemTable& table,
                       std::span<const AxisView> axes, std::span<const AxisMap> maps,
                       const PlotStyle& style, const PlotLabels& labels) {
    p.save();
    p.setRenderHint(QPainter::Antialiasing, true);
    QFont font = p.font();
    font.setPixelSize(12);
    p.setFont(font);
    const QColor text = qcolor(style.axis);
    const int spacing = g.axis_x.size() > 1 ? static_cast<int>(g.axis_x[1] - g.axis_x[0]) : g.width;
    for (std::size_t a = 0; a < axes.size() && a < g.axis_x.size(); ++a) {
        const std::size_t c = axes[a].column;
        const int x = static_cast<int>(std::lround(g.axis_x[a]));
        const int w = std::max(40, spacing - 4);
        std::string name = table.name(c);
        if (!table.unit(c).empty()) name += " [" + table.unit(c) + "]";
        if (axes[a].flipped) name += " (flipped)";
        p.setPen(text);
        p.drawText(QRect(x - w / 2, g.top - 34, w, 16), Qt::AlignCenter,
                   QString::fromStdString(name));
        // The values the axis' ends stand for (after mapping, flip, scale and pan).
        p.drawText(QRect(x - w / 2, g.top - 18, w, 16), Qt::AlignCenter,
                   QString::fromStdString(value_text(maps[a].value(1.0))));
        p.drawText(QRect(x - w / 2, g.top + g.rows + 2, w, 16), Qt::AlignCenter,
                   QString::fromStdString(value_text(maps[a].value(0.0))));
    }
    if (labels.current_item && *labels.current_item < table.size()) {
        QPainterPath path;
        bool started = false;
        for (std::size_t a = 0; a < axes.size() && a < g.axis_x.size(); ++a) {
            const double v = table.column(axes[a].column)[*labels.current_item];
            if (std::isnan(v)) {
                started = false;
                continue;
            }
            const double h = std::clamp(maps[a].height(v), 0.0, 1.0);
            const QPointF point(g.axis_x[a], g.y_of(h));
            if (started)
                path.lineTo(point);
            else
                path.moveTo(point);
            started = true;
        }
        p.setPen(QPen(kCursor, 2.0));
        p.drawPath(path);
    }
    p.setPen(text);
    std::string brushes;
    for (const std::string& b : labels.brushes) brushes += (brushes.empty() ? "" : ", ") + b;
    if (!brushes.empty())
        p.drawText(QRect(8, g.height - 16, g.width / 2, 16), Qt::AlignLeft | Qt::AlignVCenter,
                   QString::fromStdString("brushes: " + brushes));
    p.drawText(QRect(g.width / 2, g.height - 16, g.width / 2 - 8, 16),
               Qt::AlignRight | Qt::AlignVCenter, QString::fromStdString(labels.caption));
    p.restore();
}

}  // namespace fovea::instruments::explore
