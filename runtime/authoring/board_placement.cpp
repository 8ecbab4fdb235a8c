#include "runtime/authoring/board_placement.h"

#include <algorithm>

#include "runtime/authoring/board_grid.h"

namespace fovea::runtime::authoring {

namespace {

constexpr float kScreenAspect = 16.0f / 9.0f;
constexpr float kMargin = 0.04f;  // of a model's top or a backdrop, on each side

// A point `t` (0..1 each way) of the inner part of a `size` wide rectangle.
glm::vec2 inside_margin(glm::vec2 t, glm::vec2 size) {
    return size * kMargin + t * size * (1.0f - 2.0f * kMargin);
}

glm::vec3 on_canvas(glm::vec2 cell, glm::vec2 extent, const Canvas& canvas) {
    switch (canvas.kind) {
        case Canvas::Kind::Board:
            return {cell * kCellSize, 0.0f};
        case Canvas::Kind::Backdrop:  // pixels, y down as the picture's rows
            return {inside_margin(cell / extent, canvas.backdrop_size), 0.0f};
        case Canvas::Kind::Model: {
            // Columns run along x, rows along -y (front to back, left to right as seen from
            // the default camera), on the top of the model.
            const auto& b = canvas.model_bounds;
            const glm::vec2 size(b.max.x - b.min.x, b.max.y - b.min.y);
            const glm::vec2 at = inside_margin(cell / extent, size);
            return {b.min.x + at.x, b.max.y - at.y, b.max.z};
        }
    }
    return {0.0f, 0.0f, 0.0f};
}

float target_aspect(const Canvas& canvas) {
    if (canvas.kind == Canvas::Kind::Model) {
        const auto& b = canvas.model_bounds;
        const float y = b.max.y - b.min.y;
        return y > 0.0f ? std::max(b.max.x - b.min.x, 1e-3f) / y : kScreenAspect;
    }
    if (canvas.kind == Canvas::Kind::Backdrop && canvas.backdrop_size.y > 0.0f)
        return std::max(canvas.backdrop_size.x, 1e-3f) / canvas.backdrop_size.y;
    return kScreenAspect;
}

}  // namespace

void anchor_groups(Project& project, std::span<const std::size_t> block_sizes,
                   const Canvas& canvas) {
    const GridLayout grid =
        grid_layout(block_sizes, target_aspect(canvas), kCellSize.x / kCellSize.y);
    const std::size_t n = std::min(grid.centres.size(), project.groups.size());
    for (std::size_t g = 0; g < n; ++g) {
        auto& group = project.groups[g];
        models::scene::Anchor anchor;
        anchor.name = group.name;
        anchor.position = on_canvas(grid.centres[g], grid.extent, canvas);
        anchor.planar = canvas.kind != Canvas::Kind::Model;
        project.anchors.push_back(std::move(anchor));
        group.anchor = group.name;
    }
}

}  // namespace fovea::runtime::authoring
