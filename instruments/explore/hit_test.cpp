#include "instruments/explore/hit_test.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fovea::instruments::explore {

PlotHit hit_test(const PlotGeometry& g, double x, double y, double grab) {
    PlotHit hit;
    if (g.axis_x.empty()) return hit;
    std::size_t nearest = 0;
    for (std::size_t a = 1; a < g.axis_x.size(); ++a)
        if (std::abs(g.axis_x[a] - x) < std::abs(g.axis_x[nearest] - x)) nearest = a;
    const bool near_axis = std::abs(g.axis_x[nearest] - x) <= grab;
    if (y < g.top) {
        // The names sit above their axes, as wide as the spacing allows.
        const double spacing =
            g.axis_x.size() > 1 ? g.axis_x[1] - g.axis_x[0] : static_cast<double>(g.width);
        if (std::abs(g.axis_x[nearest] - x) <= std::max(20.0, spacing / 2.0))
            hit = {PlotHit::Part::AxisName, nearest};
        return hit;
    }
    if (y > g.top + g.rows) return hit;
    const double h = g.height_at(y);
    if (near_axis) return {PlotHit::Part::Axis, nearest, h};
    for (std::size_t s = 0; s < g.strips(); ++s)
        if (x > g.axis_x[s] && x < g.axis_x[s + 1])
            return {PlotHit::Part::Strip, s, h,
                    (x - g.axis_x[s]) / (g.axis_x[s + 1] - g.axis_x[s])};
    return hit;
}

std::size_t drop_gap(const PlotGeometry& g, double x) {
    std::size_t gap = 0;
    while (gap < g.axis_x.size() && g.axis_x[gap] < x) ++gap;
    return gap;
}

std::optional<BrushNode> drawn_range(const ItemTable& table, std::span<const AxisView> axes,
                                     std::span<const AxisMap> maps, std::size_t axis, double h0,
                                     double h1, double falloff) {
    if (axis >= axes.size() || axis >= maps.size()) return std::nullopt;
    const double a = maps[axis].value(std::clamp(h0, 0.0, 1.0));
    const double b = maps[axis].value(std::clamp(h1, 0.0, 1.0));
    if (!std::isfinite(a) || !std::isfinite(b)) return std::nullopt;
    BrushNode node;
    node.kind = BrushNode::Kind::Range;
    node.signal_names = {table.name(axes[axis].column)};
    node.lo = std::min(a, b);
    node.hi = std::max(a, b);
    node.falloff = falloff > 0.0 ? falloff * (node.hi - node.lo) : 0.0;
    return node;
}

std::optional<BrushNode> drawn_angle(const ItemTable& table, std::span<const AxisView> axes,
                                     std::span<const AxisMap> maps, std::size_t strip, double f0,
                                     double h0, double f1, double h1, double half_width) {
    if (strip + 1 >= axes.size() || strip + 1 >= maps.size()) return std::nullopt;
    if (std::abs(f1 - f0) < 1e-3) return std::nullopt;
    const double slope = (h1 - h0) / (f1 - f0);
    const double at_left = h0 - f0 * slope, at_right = at_left + slope;
    const std::size_t ca = axes[strip].column, cb = axes[strip + 1].column;
    const ValueRange& ra = table.range(ca);
    const ValueRange& rb = table.range(cb);
    if (ra.empty() || rb.empty() || !(ra.max > ra.min) || !(rb.max > rb.min)) return std::nullopt;
    const double va = maps[strip].value(at_left), vb = maps[strip + 1].value(at_right);
    if (!std::isfinite(va) || !std::isfinite(vb)) return std::nullopt;
    // brush.h: each axis normalised by its minimum and maximum over all items.
    const double na = (va - ra.min) / (ra.max - ra.min), nb = (vb - rb.min) / (rb.max - rb.min);
    const double degrees = std::atan(nb - na) * 180.0 / std::numbers::pi;
    BrushNode node;
    node.kind = BrushNode::Kind::Angle;
    node.signal_names = {table.name(ca), table.name(cb)};
    node.lo = std::max(-45.0, degrees - half_width);
    node.hi = std::min(45.0, degrees + half_width);
    return node;
}

std::optional<std::size_t> nearest_item(const ItemTable& table, std::span<const AxisView> axes,
                                        std::span<const AxisMap> maps, std::size_t strip,
                                        double fraction, double h, double tolerance) {
    if (strip + 1 >= axes.size() || strip + 1 >= maps.size()) return std::nullopt;
    const auto a = table.column(axes[strip].column);
    const auto b = table.column(axes[strip + 1].column);
    const AxisMap ma = maps[strip], mb = maps[strip + 1];
    std::optional<std::size_t> best;
    double best_distance = tolerance;
    for (std::size_t i = 0; i < table.size(); ++i) {
        // Drawn clamped to the axes' ends (axes.h), so measured the same way.
        const double ha = std::clamp(ma.height(a[i]), 0.0, 1.0);
        const double hb = std::clamp(mb.height(b[i]), 0.0, 1.0);
        const double d = std::abs(ha + fraction * (hb - ha) - h);  // NaN compares false
        if (d < best_distance || (d == best_distance && !best)) {
            best_distance = d;
            best = i;
        }
    }
    return best;
}

}  // namespace fovea::instruments::explore
