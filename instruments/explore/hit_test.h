#pragma once
// What a pointer position means in the parallel-coordinates plot, for the panel's mouse
// (issue #22 items 2 and 3): an axis' name (drag to reorder, double-click to flip), an
// axis line (drag along it for a range brush), a strip between two axes (drag across it
// for an angular brush), or nothing. Also the brushes a drag draws, in the values and
// normalisation of brush.h, and the item whose line passes nearest a point (detail on
// demand). Measured with the same geometry the rasteriser draws with.
// Pure: any thread.

#include <cstddef>
#include <optional>
#include <span>

#include "instruments/explore/axes.h"
#include "instruments/explore/brush.h"
#include "instruments/explore/geometry.h"
#include "instruments/explore/item_table.h"

namespace fovea::instruments::explore {

struct PlotHit {
    enum class Part { None, AxisName, Axis, Strip };
    Part part = Part::None;
    std::size_t axis = 0;   // AxisName, Axis: that axis; Strip: the axis on its left
    double height = 0.0;    // Axis, Strip: the height at the point (0 bottom, 1 top)
    double fraction = 0.0;  // Strip: 0 at the left axis, 1 at the right one
};

// `grab` is how far from an axis line (pixels) a point still counts as on it.
PlotHit hit_test(const PlotGeometry& g, double x, double y, double grab = 8.0);

// The gap (0 .. axes) nearest to x, where an axis dragged there is dropped (move_axis).
std::size_t drop_gap(const PlotGeometry& g, double x);

// The range brush a drag along `axis` from height h0 to h1 draws: the values the two
// heights stand for, in order; `falloff` > 0 makes it smooth by that fraction of the
// drawn range (brush.h). Nullopt for a constant axis.
std::optional<BrushNode> drawn_range(const ItemTable& table, std::span<const AxisView> axes,
                                     std::span<const AxisMap> maps, std::size_t axis, double h0,
                                     double h1, double falloff = 0.0);

// The angular brush a line drawn across `strip` from (f0, h0) to (f1, h1) draws: the
// line is extended to both axes, their heights turned into values and the values into
// brush.h's normalisation, whose angle +- `half_width` degrees is the brush. Nullopt
// when the line is (nearly) vertical or an axis is constant.
std::optional<BrushNode> drawn_angle(const ItemTable& table, std::span<const AxisView> axes,
                                     std::span<const AxisMap> maps, std::size_t strip, double f0,
                                     double h0, double f1, double h1, double half_width = 5.0);

// The item whose line passes nearest height h at `fraction` of `strip`, if one passes
// within `tolerance` (in heights). Ties: the earlier item.
std::optional<std::size_t> nearest_item(const ItemTable& table, std::span<const AxisView> axes,
                                        std::span<const AxisMap> maps, std::size_t strip,
                                        double fraction, double h, double tolerance);

}  // namespace fovea::instruments::explore
