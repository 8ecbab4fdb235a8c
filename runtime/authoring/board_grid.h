#pragma once
// A tidy grid of anchors for a generated board: the groups of one block (one sending
// node on one bus, say) stay together as a near-square block of cells (a single block
// takes the screen's aspect instead), blocks sit side
// by side in shelves (rows of blocks, left to right, top to bottom, half a cell apart),
// and the shelf width is chosen so that the whole grid has about the aspect ratio of
// the screen it is framed on. Positions are in cell units: cell (0, 0) spans
// [0, 1] x [0, 1], so its centre is (0.5, 0.5); callers scale to a 2D board's pixels or
// to the top face of a 3D model's bounding box.
// Thread contract: pure functions, any thread.

#include <cstddef>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

namespace fovea::runtime::authoring {

struct GridLayout {
    std::vector<glm::vec2> centres;   // per item, in cell units
    std::vector<glm::vec2> block_at;  // per block: its top-left corner, in cell units
    glm::vec2 extent{0.0f};           // columns and rows the grid spans
};

// `block_sizes`: how many items each block holds, in the order the items come (the
// items of block 0 first, then block 1, ...). `aspect`: the width/height the grid should
// have, measured in cells of `cell_aspect` (a cell's width/height when drawn).
GridLayout grid_layout(std::span<const std::size_t> block_sizes, float aspect,
                       float cell_aspect = 1.0f);

}  // namespace fovea::runtime::authoring
