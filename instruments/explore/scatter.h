#pragma once
// The explore panel's linked scatterplot (issue #22 item 2; thesis 5.3: the same items
// and brushes as the parallel coordinates): every item a point at (value of X, value of
// Y), each axis min-max mapped with its view's flip, scale and pan (axes.h), context
// weight 1 - doi and focus weight doi accumulated per pixel and shaded like the plot
// (density.h), so that overplotting reads as density. Plus the inverse: the values a
// point of the picture stands for, which a rectangle brush drawn on it needs.
// Pure: any thread.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

#include "instruments/explore/axes.h"
#include "instruments/explore/image.h"
#include "instruments/explore/item_table.h"

namespace fovea::instruments::explore {

struct ScatterRequest {
    const ItemTable* table = nullptr;
    std::span<const float> doi;  // per item; empty: all context
    AxisView x, y;               // their columns and views
    int width = 320, height = 320;
    int margin = 28;  // on every side: the points lie in [margin, size - margin)
    PlotStyle style;
};

// Where the points lie and what a pixel stands for.
struct ScatterFrame {
    double left = 0, top = 0, width = 1, height = 1;  // the point area, in pixels
    AxisMap x, y;                                     // value -> height in [0, 1]
    double px(double value) const { return left + x.height(value) * width; }
    double py(double value) const { return top + (1.0 - y.height(value)) * height; }
    double x_value(double px) const { return x.value((px - left) / width); }
    double y_value(double py) const { return y.value(1.0 - (py - top) / height); }
    // The pixel a point is drawn in: inside the area, its top and right ends included.
    int column(double value) const {
        return static_cast<int>(std::min(left + width - 1, std::floor(px(value))));
    }
    int row(double value) const {
        return static_cast<int>(std::min(top + height - 1, std::floor(py(value))));
    }
};

ScatterFrame scatter_frame(const ScatterRequest& request);

// Renders into `out` (resized to the request's size).
void render_scatter(const ScatterRequest& request, Image& out);

}  // namespace fovea::instruments::explore
