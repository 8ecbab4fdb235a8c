#include "instruments/explore/brush_eval.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "models/parallel.h"

namespace fovea::instruments::explore {

namespace {

using Kind = BrushNode::Kind;
constexpr std::size_t kBlock = 4096;

// Sharp brushes are this smooth brush with F = 0.
inline float range_doi(double v, double lo, double hi, double falloff) {
    if (v >= lo && v <= hi) return 1.0f;
    if (!(falloff > 0.0) || std::isnan(v)) return 0.0f;
    const double outside = v < lo ? lo - v : v - hi;
    return static_cast<float>(std::max(0.0, 1.0 - outside / falloff));
}

// atan(d) <= deg  <=>  d <= tan(deg) for deg in (-90, 90); the angles a brush is most
// often given (0 and +-45 degrees) get their exact slopes, so an item exactly on such a
// boundary is inside as the definition says.
double slope_of(double degrees) {
    if (degrees >= 90.0) return std::numeric_limits<double>::infinity();
    if (degrees <= -90.0) return -std::numeric_limits<double>::infinity();
    if (degrees == 0.0) return 0.0;
    if (degrees == 45.0) return 1.0;
    if (degrees == -45.0) return -1.0;
    return std::tan(degrees * std::numbers::pi / 180.0);
}

// Normalisation of a column to [0, 1] by its range over the items; a constant column
// sits at 0.5 (its min and max give no scale).
void normalisation(const ValueRange& r, double& min, double& scale) {
    if (r.empty()) {
        min = 0.0;
        scale = std::numeric_limits<double>::quiet_NaN();
    } else if (r.max > r.min) {
        min = r.min;
        scale = 1.0 / (r.max - r.min);
    } else {
        min = r.min - 0.5;  // (v - min) * 1 = 0.5
        scale = 1.0;
    }
}

}  // namespace

models::Expected<BoundBrush, ExprError> BoundBrush::bind(const BrushNode& brush,
                                                         const ItemTable& table) {
    // Every name first, so the error is at the first unknown one.
    std::vector<const BrushNode*> pending{&brush};
    while (!pending.empty()) {
        const BrushNode* n = pending.back();
        pending.pop_back();
        for (std::size_t i = 0; i < n->signal_names.size(); ++i)
            if (!table.column_of(n->signal_names[i])) {
                std::string names;
                for (std::size_t c = 0; c < table.column_count(); ++c)
                    names += (c ? ", " : "") + table.name(c);
                return models::unexpected(
                    ExprError{n->signal_columns[i],
                              fmt::format("'{}' is not one of the explored signals ({})",
                                          n->signal_names[i], names.empty() ? "none" : names)});
            }
        for (const auto& o : n->operands) pending.push_back(&o);
    }
    BoundBrush b;
    compile(brush, table, b.program_, 1, b.depth_);
    return b;
}

void BoundBrush::compile(const BrushNode& node, const ItemTable& table, std::vector<Op>& program,
                         int depth, int& max_depth) {
    max_depth = std::max(max_depth, depth);
    for (std::size_t i = 0; i < node.operands.size(); ++i)
        compile(node.operands[i], table, program, depth + static_cast<int>(i), max_depth);
    Op op{.kind = node.kind, .lo = node.lo, .hi = node.hi, .falloff = node.falloff};
    if (!node.signal_names.empty()) op.a = *table.column_of(node.signal_names[0]);
    if (node.signal_names.size() > 1) op.b = *table.column_of(node.signal_names[1]);
    if (node.kind == Kind::Angle) {
        normalisation(table.range(op.a), op.a_min, op.a_scale);
        normalisation(table.range(op.b), op.b_min, op.b_scale);
        op.slope_lo = slope_of(node.lo);
        op.slope_hi = slope_of(node.hi);
    }
    program.push_back(op);
}

void BoundBrush::run(const ItemTable& table, std::size_t begin, std::size_t count, float* stack,
                     float* out) const {
    int top = 0;  // blocks in use
    for (std::size_t p = 0; p < program_.size(); ++p) {
        const Op& op = program_[p];
        const bool last = p + 1 == program_.size();
        switch (op.kind) {
            case Kind::Range: {
                float* r = last ? out : stack + static_cast<std::size_t>(top++) * kBlock;
                const double* v = table.column(op.a).data() + begin;
                for (std::size_t i = 0; i < count; ++i)
                    r[i] = range_doi(v[i], op.lo, op.hi, op.falloff);
                break;
            }
            case Kind::Angle: {
                float* r = last ? out : stack + static_cast<std::size_t>(top++) * kBlock;
                const double* a = table.column(op.a).data() + begin;
                const double* b = table.column(op.b).data() + begin;
                for (std::size_t i = 0; i < count; ++i) {
                    const double d =
                        (b[i] - op.b_min) * op.b_scale - (a[i] - op.a_min) * op.a_scale;
                    r[i] = d >= op.slope_lo && d <= op.slope_hi ? 1.0f : 0.0f;  // NaN: 0
                }
                break;
            }
            case Kind::Not: {
                float* x = stack + static_cast<std::size_t>(top - 1) * kBlock;
                float* r = last ? out : x;
                for (std::size_t i = 0; i < count; ++i) r[i] = 1.0f - x[i];
                break;
            }
            case Kind::And:
            case Kind::Or: {
                top -= 2;
                const float* x = stack + static_cast<std::size_t>(top) * kBlock;
                const float* y = x + kBlock;
                float* r = last ? out : stack + static_cast<std::size_t>(top++) * kBlock;
                if (op.kind == Kind::And)
                    for (std::size_t i = 0; i < count; ++i)
                        r[i] = std::max(0.0f, x[i] + y[i] - 1.0f);
                else
                    for (std::size_t i = 0; i < count; ++i) r[i] = std::min(1.0f, x[i] + y[i]);
                break;
            }
        }
    }
}

void BoundBrush::evaluate(const ItemTable& table, std::span<float> doi, int threads) const {
    const std::size_t blocks = (table.size() + kBlock - 1) / kBlock;
    const int workers = std::max(1, threads);
    std::vector<float> stacks(static_cast<std::size_t>(workers) * static_cast<std::size_t>(depth_) *
                              kBlock);
    // Units of 16 blocks: coarse enough for the pool, fine enough to balance.
    constexpr std::size_t kBlocksPerUnit = 16;
    models::parallel_for(
        (blocks + kBlocksPerUnit - 1) / kBlocksPerUnit, workers, [&](std::size_t unit, int worker) {
            float* stack = stacks.data() + static_cast<std::size_t>(worker) *
                                               static_cast<std::size_t>(depth_) * kBlock;
            const std::size_t last = std::min(blocks, (unit + 1) * kBlocksPerUnit);
            for (std::size_t k = unit * kBlocksPerUnit; k < last; ++k) {
                const std::size_t begin = k * kBlock;
                const std::size_t n = std::min(kBlock, table.size() - begin);
                run(table, begin, n, stack, doi.data() + begin);
            }
        });
}

std::vector<float> BoundBrush::evaluate(const ItemTable& table, int threads) const {
    std::vector<float> doi(table.size());
    evaluate(table, doi, threads);
    return doi;
}

float BoundBrush::evaluate_item(const ItemTable& table, std::size_t item) const {
    std::vector<float> stack(static_cast<std::size_t>(depth_) * kBlock);
    float out = 0.0f;
    run(table, item, 1, stack.data(), &out);
    return out;
}

}  // namespace fovea::instruments::explore
