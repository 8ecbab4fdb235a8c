#pragma once
// A uniform grid over the screen for the spring solver's neighbour queries. With
// cells as large as the largest instrument plus the minimum distance, two instruments
// that can interact have centres in the same or adjacent cells, so one query looks at
// 3x3 cells and a whole pass costs O(n) instead of O(n^2).
// Per-point queries return candidates in ascending index order; the pair walk goes
// cell by cell, which is faster and just as deterministic.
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
    void build(std::span<const glm::vec2> centres, glm::vec2 origin, glm::vec2 extent,
               glm::vec2 cell);

    // Every j > i whose cell touches i's cell, ascending.
    void candidates(std::size_t i, std::vector<std::uint32_t>& out) const;

    std::size_t cell_count() const { return cells_x_ * cells_y_; }

    // Calls visit(i, j) with i < j once for every pair in the same or adjacent cells,
    // cell by cell (deterministic for the same points; not in index order).
    template <class F>
    void for_each_close_pair(F&& visit) const {
        for (std::size_t cy = 0; cy < cells_y_; ++cy)
            for (std::size_t cx = 0; cx < cells_x_; ++cx) {
                const std::size_t c = cy * cells_x_ + cx;
                for (std::uint32_t a = start_[c]; a < start_[c + 1]; ++a) {
                    const std::uint32_t i = items_[a];
                    for (std::uint32_t b = a + 1; b < start_[c + 1]; ++b)
                        visit_ordered(i, items_[b], visit);
                    // Half the neighbourhood, so each pair of cells is visited once.
                    if (cx + 1 < cells_x_) visit_cell(i, c + 1, visit);
                    if (cy + 1 < cells_y_) {
                        if (cx > 0) visit_cell(i, c + cells_x_ - 1, visit);
                        visit_cell(i, c + cells_x_, visit);
                        if (cx + 1 < cells_x_) visit_cell(i, c + cells_x_ + 1, visit);
                    }
                }
            }
    }

  private:
    template <class F>
    static void visit_ordered(std::uint32_t a, std::uint32_t b, F& visit) {
        if (a < b)
            visit(a, b);
        else
            visit(b, a);
    }
    template <class F>
    void visit_cell(std::uint32_t i, std::size_t cell, F& visit) const {
        for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k)
            visit_ordered(i, items_[k], visit);
    }
    std::size_t cell_of(glm::vec2 p) const;

    glm::vec2 origin_{0.0f};
    glm::vec2 inverse_cell_{1.0f};
    std::size_t cells_x_ = 1, cells_y_ = 1;
    std::vector<std::uint32_t> cell_;   // per point
    std::vector<std::uint32_t> start_;  // per cell + 1: offsets into items_
    std::vector<std::uint32_t> items_;  // point indices grouped by cell, ascending within a cell
    std::vector<std::uint32_t> scratch_;
};

}  // namespace fovea::layouts::detail
