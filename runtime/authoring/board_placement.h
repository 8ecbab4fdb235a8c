#pragma once
// Anchors for the groups of a generated project: each group gets an [[anchor]] of its
// own name at a cell of a tidy grid (board_grid.h), the groups of one block (one
// sending node on one bus; one Modbus device) together. The grid lies on what the
// board shows: a 2D board of its own (cells of kCellSize pixels), a 2D backdrop (spread
// over its picture) or a 3D model (spread over the top face of its bounding box).
// Thread contract: pure functions, any thread.

#include <span>

#include <glm/vec2.hpp>

#include "models/scene/mesh.h"
#include "runtime/project.h"

namespace fovea::runtime::authoring {

struct Canvas {
    enum class Kind { Board, Model, Backdrop };
    Kind kind = Kind::Board;
    models::scene::Bounds model_bounds;  // Model
    glm::vec2 backdrop_size{0.0f};       // Backdrop: its pixels
};

// A 2D board's cell: room for an LED (130 x 26 px) and the minimum distance around it
// at full size, and more, since the board is framed to the screen and instruments grow.
inline constexpr glm::vec2 kCellSize{190.0f, 60.0f};

// Appends one anchor per group (named as the group) and sets each group's `anchor`.
// `block_sizes`: how many of the groups, in their order, belong to each block.
void anchor_groups(Project& project, std::span<const std::size_t> block_sizes,
                   const Canvas& canvas);

}  // namespace fovea::runtime::authoring
