#include "instruments/explore/geometry.h"

#include <algorithm>

namespace fovea::instruments::explore {

PlotGeometry plot_geometry(int width, int height, std::size_t axes, PlotMargins m) {
    PlotGeometry g{.width = width, .height = height, .top = m.top};
    g.rows = std::max(1, height - m.top - m.bottom);
    const double left = m.left, right = std::max<double>(left + 1, width - m.right);
    if (axes == 1) g.axis_x.push_back((left + right) / 2.0);
    for (std::size_t i = 0; axes > 1 && i < axes; ++i)
        g.axis_x.push_back(left +
                           (right - left) * static_cast<double>(i) / static_cast<double>(axes - 1));
    return g;
}

}  // namespace fovea::instruments::explore
