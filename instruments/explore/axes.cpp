#include "instruments/explore/axes.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fovea::instruments::explore {

std::string_view to_string(Mapping m) {
    switch (m) {
        case Mapping::MinMax:
            return "minmax";
        case Mapping::ZeroAligned:
            return "zero";
        case Mapping::Common:
            return "common";
    }
    return "minmax";
}

std::optional<Mapping> parse_mapping(std::string_view text) {
    for (Mapping m : {Mapping::MinMax, Mapping::ZeroAligned, Mapping::Common})
        if (text == to_string(m)) return m;
    return std::nullopt;
}

double AxisMap::value(double height) const {
    return gain != 0.0 ? (height - offset) / gain : std::numeric_limits<double>::quiet_NaN();
}

namespace {

// min .. max onto 0 .. 1; a constant or empty column sits in the middle.
AxisMap span_map(double min, double max) {
    if (!(max > min)) return {0.5, 0.0};
    return {-min / (max - min), 1.0 / (max - min)};
}

// Zero at one height z on every axis (thesis 5.3.2 (a)). Each axis, widened to hold 0,
// needs the fraction below zero -min / (max - min) of its height under z; z is the
// largest such fraction, and each axis takes the largest gain that fits above and below.
std::vector<AxisMap> zero_aligned(const ItemTable& table, std::span<const AxisView> axes) {
    double z = 0.0;
    for (const AxisView& a : axes) {
        const ValueRange& r = table.range(a.column);
        if (r.empty()) continue;
        const double lo = std::min(r.min, 0.0), hi = std::max(r.max, 0.0);
        if (hi > lo) z = std::max(z, -lo / (hi - lo));
    }
    std::vector<AxisMap> maps;
    for (const AxisView& a : axes) {
        const ValueRange& r = table.range(a.column);
        double gain = std::numeric_limits<double>::infinity();
        if (!r.empty()) {
            if (r.max > 0.0) gain = std::min(gain, (1.0 - z) / r.max);
            if (r.min < 0.0) gain = std::min(gain, z / -r.min);
        }
        maps.push_back({z, std::isfinite(gain) ? gain : 0.0});
    }
    return maps;
}

}  // namespace

std::vector<AxisMap> axis_maps(const ItemTable& table, std::span<const AxisView> axes,
                               Mapping mapping) {
    std::vector<AxisMap> maps;
    if (mapping == Mapping::ZeroAligned) {
        maps = zero_aligned(table, axes);
    } else if (mapping == Mapping::Common) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const AxisView& a : axes)
            if (const ValueRange& r = table.range(a.column); !r.empty())
                lo = std::min(lo, r.min), hi = std::max(hi, r.max);
        maps.assign(axes.size(), span_map(lo, hi));
    } else {
        for (const AxisView& a : axes) {
            const ValueRange& r = table.range(a.column);
            maps.push_back(r.empty() ? AxisMap{} : span_map(r.min, r.max));
        }
    }
    // Flip, scale and pan act on heights: h' = 0.5 + scale * (+-1) * (h - 0.5) + pan.
    for (std::size_t i = 0; i < axes.size(); ++i) {
        const double k = axes[i].scale * (axes[i].flipped ? -1.0 : 1.0);
        maps[i] = {0.5 + k * (maps[i].offset - 0.5) + axes[i].pan, k * maps[i].gain};
    }
    return maps;
}

void move_axis(std::vector<AxisView>& axes, std::size_t from, std::size_t to_gap) {
    if (from >= axes.size()) return;
    to_gap = std::min(to_gap, axes.size());
    const AxisView moved = axes[from];
    axes.erase(axes.begin() + static_cast<std::ptrdiff_t>(from));
    if (to_gap > from) --to_gap;
    axes.insert(axes.begin() + static_cast<std::ptrdiff_t>(to_gap), moved);
}

}  // namespace fovea::instruments::explore
