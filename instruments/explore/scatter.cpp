#include "instruments/explore/scatter.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "instruments/explore/density.h"

namespace fovea::instruments::explore {

namespace {

// As the plot's: a pixel holding four times the average point count is full, and never
// fewer than a few points, so that a handful of items still shows its overlap.
constexpr double kMinReference = 4.0;

}  // namespace

ScatterFrame scatter_frame(const ScatterRequest& r) {
    ScatterFrame f;
    f.left = f.top = r.margin;
    f.width = std::max(1, r.width - 2 * r.margin);
    f.height = std::max(1, r.height - 2 * r.margin);
    const std::vector<AxisView> axes{r.x, r.y};
    const auto maps = axis_maps(*r.table, axes, Mapping::MinMax);
    f.x = maps[0];
    f.y = maps[1];
    return f;
}

void render_scatter(const ScatterRequest& r, Image& out) {
    out.width = r.width;
    out.height = r.height;
    out.rgba.assign(static_cast<std::size_t>(r.width) * r.height * 4, 0);
    const std::size_t pixels = static_cast<std::size_t>(r.width) * r.height;
    std::vector<float> context(pixels, 0.0f), focus(pixels, 0.0f);
    const ScatterFrame f = scatter_frame(r);
    const auto xs = r.table->column(r.x.column), ys = r.table->column(r.y.column);
    const bool has_doi = r.doi.size() == r.table->size();
    double focus_sum = 0.0;
    for (std::size_t i = 0; i < r.table->size(); ++i) {
        const double hx = f.x.height(xs[i]), hy = f.y.height(ys[i]);
        if (!(hx >= 0.0 && hx <= 1.0 && hy >= 0.0 && hy <= 1.0)) continue;  // NaN, zoomed out
        const std::size_t at = static_cast<std::size_t>(f.row(ys[i])) * r.width + f.column(xs[i]);
        const float d = has_doi ? r.doi[i] : 0.0f;
        context[at] += 1.0f - d;
        focus[at] += d;
        focus_sum += d;
    }
    const double area = f.width * f.height;
    const auto reference = [&](double points) {
        return static_cast<float>(std::max(kMinReference, 4.0 * points / area));
    };
    const DensityShade shade(r.style, reference(static_cast<double>(r.table->size()) - focus_sum),
                             reference(focus_sum));
    for (std::size_t p = 0; p < pixels; ++p) shade.shade(context[p], focus[p], &out.rgba[p * 4]);
}

}  // namespace fovea::instruments::explore
