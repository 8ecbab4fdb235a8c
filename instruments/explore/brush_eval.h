#pragma once
// A brush (brush.h) bound to the columns of an item table and evaluated for every item:
// the degree of interest per item, in [0, 1]. Evaluation runs the expression as a small
// postfix program over blocks of items, each operation a tight loop over the block, on
// the shared pool's threads (models/parallel.h); the result depends only on the items.
// Immutable after bind(): any thread.

#include <cstddef>
#include <span>
#include <vector>

#include "instruments/explore/brush.h"
#include "instruments/explore/item_table.h"
#include "models/expected.h"

namespace fovea::instruments::explore {

class BoundBrush {
  public:
    // Every signal the brush names must be a column of `table` (the error is at the
    // name). The angular brush's normalisation takes the columns' ranges over the table.
    static models::Expected<BoundBrush, ExprError> bind(const BrushNode& brush,
                                                        const ItemTable& table);

    // doi.size() must be table.size().
    void evaluate(const ItemTable& table, std::span<float> doi, int threads = 2) const;
    std::vector<float> evaluate(const ItemTable& table, int threads = 2) const;
    // One item (detail on demand, tests).
    float evaluate_item(const ItemTable& table, std::size_t item) const;

  private:
    struct Op {
        BrushNode::Kind kind;
        std::size_t a = 0, b = 0;  // columns
        double lo = 0, hi = 0, falloff = 0;
        // Angle: the columns' normalisation (value - min) * scale, and the slope limits
        // tan(lo), tan(hi) that atan(b - a) is compared by.
        double a_min = 0, a_scale = 0, b_min = 0, b_scale = 0;
        double slope_lo = 0, slope_hi = 0;
    };
    static void compile(const BrushNode& node, const ItemTable& table, std::vector<Op>& program,
                        int depth, int& max_depth);
    void run(const ItemTable& table, std::size_t begin, std::size_t count, float* stack,
             float* out) const;

    std::vector<Op> program_;  // postfix
    int depth_ = 0;            // stack blocks needed
};

}  // namespace fovea::instruments::explore
