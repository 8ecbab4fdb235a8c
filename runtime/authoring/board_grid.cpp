#include "runtime/authoring/board_grid.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace fovea::runtime::authoring {

namespace {

constexpr float kBlockGap = 0.5f;  // cells between blocks, so nodes read as groups

// Columns of a block: `block_aspect` (width / height) once drawn, cells being
// cell_aspect wide per unit high.
std::size_t block_columns(std::size_t items, float block_aspect, float cell_aspect) {
    const double columns =
        std::ceil(std::sqrt(static_cast<double>(items) * block_aspect / cell_aspect));
    return std::clamp<std::size_t>(static_cast<std::size_t>(columns), 1,
                                   std::max<std::size_t>(items, 1));
}

struct Shelves {
    std::vector<glm::vec2> corners;
    glm::vec2 extent{0.0f};
};

// Blocks left to right until `width` cells are full, then the next shelf below.
Shelves shelve(std::span<const std::size_t> sizes, float width, float block_aspect,
               float cell_aspect) {
    Shelves out;
    float x = 0.0f, y = 0.0f, shelf_height = 0.0f;
    for (std::size_t items : sizes) {
        const auto columns = static_cast<float>(block_columns(items, block_aspect, cell_aspect));
        const auto rows = std::ceil(static_cast<float>(items) / columns);
        if (x > 0.0f && x + columns > width) {
            y += shelf_height + kBlockGap;
            x = 0.0f;
            shelf_height = 0.0f;
        }
        out.corners.emplace_back(x, y);
        out.extent.x = std::max(out.extent.x, x + columns);
        shelf_height = std::max(shelf_height, rows);
        x += columns + kBlockGap;
    }
    out.extent.y = y + shelf_height;
    return out;
}

}  // namespace

GridLayout grid_layout(std::span<const std::size_t> block_sizes, float aspect, float cell_aspect) {
    GridLayout grid;
    const std::size_t total =
        std::accumulate(block_sizes.begin(), block_sizes.end(), std::size_t{0});
    if (total == 0) return grid;
    // One block is the whole grid: it takes the target's aspect. Several are near square
    // each, and the shelf width brings the whole near the target.
    const float block_aspect = block_sizes.size() == 1 ? aspect : 1.0f;
    // Try every shelf width and keep the one whose drawn aspect is nearest the target.
    Shelves best;
    double best_error = INFINITY;
    const std::size_t widest = total + block_sizes.size();
    for (std::size_t width = 1; width <= widest; ++width) {
        Shelves s = shelve(block_sizes, static_cast<float>(width), block_aspect, cell_aspect);
        const double drawn = static_cast<double>(s.extent.x) * cell_aspect / s.extent.y;
        const double error = std::abs(std::log(drawn / aspect));
        if (error < best_error - 1e-9) best_error = error, best = std::move(s);
    }
    grid.block_at = best.corners;
    grid.extent = best.extent;
    for (std::size_t b = 0; b < block_sizes.size(); ++b) {
        const std::size_t columns = block_columns(block_sizes[b], block_aspect, cell_aspect);
        for (std::size_t i = 0; i < block_sizes[b]; ++i)
            grid.centres.push_back(best.corners[b] +
                                   glm::vec2(static_cast<float>(i % columns) + 0.5f,
                                             static_cast<float>(i / columns) + 0.5f));
    }
    return grid;
}

}  // namespace fovea::runtime::authoring
