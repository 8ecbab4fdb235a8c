#pragma once
// The axes of the parallel-coordinates plot and how values map onto them (thesis
// 5.3.2): each axis shows one column of the item table (a column may have several
// axes); a mapping for all axes (min-max per axis, zero at one height on every axis,
// or one common scale), and per axis a flip, a scale and a pan. Heights run from 0 at
// the bottom of an axis to 1 at its top; what maps outside is drawn at the axis' end.
// Plain values: any thread.

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "instruments/explore/item_table.h"

namespace fovea::instruments::explore {

enum class Mapping {
    MinMax,       // each axis from its minimum (bottom) to its maximum (top)
    ZeroAligned,  // zero at the same height on every axis, each axis as large as fits
    Common,       // one scale for all: the smallest minimum to the largest maximum
};
std::string_view to_string(Mapping m);
std::optional<Mapping> parse_mapping(std::string_view text);  // "minmax", "zero", "common"

struct AxisView {
    std::size_t column = 0;  // of the item table
    bool flipped = false;    // top-down instead of bottom-up
    double scale = 1.0;      // zoom about the axis' middle
    double pan = 0.0;        // in axis heights, upwards
    bool operator==(const AxisView&) const = default;
};

// height = offset + gain * value.
struct AxisMap {
    double offset = 0.5, gain = 0.0;
    double height(double value) const { return offset + gain * value; }
    // The value shown at a height (the mapping's inverse; NaN for a constant axis).
    double value(double height) const;
    bool operator==(const AxisMap&) const = default;
};

std::vector<AxisMap> axis_maps(const ItemTable& table, std::span<const AxisView> axes,
                               Mapping mapping);

// Moves the axis at `from` so that it lands in the gap before `to` (0 .. axes.size():
// the gap at the left end, between two axes, or at the right end), as a drop does.
void move_axis(std::vector<AxisView>& axes, std::size_t from, std::size_t to_gap);

}  // namespace fovea::instruments::explore
