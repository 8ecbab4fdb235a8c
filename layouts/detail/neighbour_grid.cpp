#include "layouts/detail/neighbour_grid.h"

#include <algorithm>
#include <cmath>

namespace fovea::layouts::detail {

namespace {
// Bounds the cell count when instruments are tiny against the screen: beyond this
// the grid costs more to clear than it saves.
constexpr std::size_t kMaxCellsPerAxis = 1024;

std::size_t axis_cells(float extent, float cell) {
    if (!(cell > 0.0f) || !(extent > 0.0f)) return 1;
    const double n = std::ceil(static_cast<double>(extent) / cell);
    return static_cast<std::size_t>(std::clamp(n, 1.0, static_cast<double>(kMaxCellsPerAxis)));
}
}  // namespace

void NeighbourGrid::build(std::span<const glm::vec2> centres, glm::vec2 origin, glm::vec2 extent,
                          glm::vec2 cell) {
    origin_ = origin;
    cells_x_ = axis_cells(extent.x, cell.x);
    cells_y_ = axis_cells(extent.y, cell.y);
    // Cells at least `cell` wide even when the count was clamped.
    inverse_cell_ = {static_cast<float>(cells_x_) / std::max(extent.x, cell.x * cells_x_),
                     static_cast<float>(cells_y_) / std::max(extent.y, cell.y * cells_y_)};
    const std::size_t n = centres.size();
    cell_.resize(n);
    start_.assign(cell_count() + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        cell_[i] = static_cast<std::uint32_t>(cell_of(centres[i]));
        ++start_[cell_[i] + 1];
    }
    for (std::size_t c = 0; c < cell_count(); ++c) start_[c + 1] += start_[c];
    items_.resize(n);
    std::vector<std::uint32_t>& fill = scratch_;
    fill.assign(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) items_[fill[cell_[i]]++] = static_cast<std::uint32_t>(i);
}

std::size_t NeighbourGrid::cell_of(glm::vec2 p) const {
    const auto axis = [](float v, float origin, float inverse, std::size_t cells) {
        const float f = (v - origin) * inverse;
        if (!(f > 0.0f)) return std::size_t{0};  // also NaN
        return std::min(static_cast<std::size_t>(f), cells - 1);
    };
    return axis(p.y, origin_.y, inverse_cell_.y, cells_y_) * cells_x_ +
           axis(p.x, origin_.x, inverse_cell_.x, cells_x_);
}

void NeighbourGrid::candidates(std::size_t i, std::vector<std::uint32_t>& out) const {
    out.clear();
    const std::size_t c = cell_[i];
    const std::size_t cx = c % cells_x_, cy = c / cells_x_;
    const std::size_t x0 = cx > 0 ? cx - 1 : 0, x1 = std::min(cx + 1, cells_x_ - 1);
    const std::size_t y0 = cy > 0 ? cy - 1 : 0, y1 = std::min(cy + 1, cells_y_ - 1);
    for (std::size_t y = y0; y <= y1; ++y)
        for (std::size_t x = x0; x <= x1; ++x) {
            const std::size_t cell = y * cells_x_ + x;
            for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k)
                if (items_[k] > i) out.push_back(items_[k]);
        }
    // Few candidates: insertion sort beats std::sort here.
    for (std::size_t a = 1; a < out.size(); ++a) {
        const std::uint32_t v = out[a];
        std::size_t b = a;
        for (; b > 0 && out[b - 1] > v; --b) out[b] = out[b - 1];
        out[b] = v;
    }
}

}  // namespace fovea::layouts::detail
