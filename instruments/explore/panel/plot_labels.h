#pragma once
// What the Qt-free rasteriser (plot_renderer.h) leaves to Qt: each axis' name and unit
// above it and the values at its top and bottom, the item at the replay cursor as a
// highlighted polyline (issue #22 item 4: "the current time is highlighted in the
// plot"), and the brushes' names. `fovea render --panel explore` paints these over the
// rasterised plot. GUI thread (QPainter on a QImage: any one thread at a time).

#include <QImage>
#include <QPainter>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "instruments/explore/axes.h"
#include "instruments/explore/geometry.h"
#include "instruments/explore/image.h"
#include "instruments/explore/item_table.h"

namespace fovea::instruments::explore {

struct PlotLabels {
    std::vector<std::string> brushes;         // names, listed at the bottom left
    std::optional<std::size_t> current_item;  // the item at the replay cursor
    std::string caption;                      // e.g. the cursor's time, bottom right
};

// A press that moves less than this many pixels is a click, not a drag (the plot's axes and
// brushes, the scatterplot's rectangle).
inline constexpr double kClickPx = 4;

// An axis value or brush bound as the panel shows it: 4 significant digits, "-" for NaN.
std::string value_text(double v);

// A deep copy of a rasterised plot.
QImage to_qimage(const Image& image);

void paint_plot_labels(QPainter& painter, const PlotGeometry& geometry, const ItemTable& table,
                       std::span<const AxisView> axes, std::span<const AxisMap> maps,
                       const PlotStyle& style, const PlotLabels& labels);

}  // namespace fovea::instruments::explore
