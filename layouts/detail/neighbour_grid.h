#pragma once
// A uniform grid over the screen for the spring solver's neighbour queries. With
// cells as large as the largest instrument plus the minimum distance, two instruments
// that can interact have centres in the same or adjacent cells, so one query looks at
// 3x3 cells and a whole pass costs O(n) instead of O(n^2).
// Candidates come back in ascending index order, the order an all-pairs loop visits
// them, so the solver gives bit-identical results with either neighbour search.
// Thread contract: one grid per solver; not shared.

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

namespace fovea::layouts::detail {

class NeighbourGrid {
public:
    // Buckets `centres` (counting sort). Points outside [origin, origin + extent] go
    // to the border cells, which keeps queries correct, only slower.
    void build(std::span<const glm::vec2> centres, glm::vec2 origin, glm::vec2 extent, glm::vec2 cell);

    // Every j > i whose cell touches i's cell, ascending.
    void candidates(std::size_t i, std::vector<std::uint32_t>& out) const { collect(i, true, out); }
    // Every j != i whose cell touches i's cell, ascending.
    void neighbours(std::size_t i, std::vector<std::uint32_t>& out) const { collect(i, false, out); }

    std::size_t cell_count() const { return cells_x_ * cells_y_; }

private:
    std::size_t cell_of(glm::vec2 p) const;
    void collect(std::size_t i, bool only_greater, std::vector<std::uint32_t>& out) const;

    glm::vec2 origin_{0.0f};
    glm::vec2 inverse_cell_{1.0f};
    std::size_t cells_x_ = 1, cells_y_ = 1;
    std::vector<std::uint32_t> cell_;   // per point
    std::vector<std::uint32_t> start_;  // per cell + 1: offsets into items_
    std::vector<std::uint32_t> items_;  // point indices grouped by cell, ascending within a cell
    std::vector<std::uint32_t> scratch_;
};

}  // namespace fovea::layouts::detail
