#pragma once
// Shared by the layouts tests and benchmarks: random instruments with anchors spread
// over the screen, and an overlap count that does not trust the solver's own.

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "layouts/rect.h"
#include "layouts/spring_solver.h"

namespace fovea::layouts::testing {

// `n` instruments whose areas add up to `fill` of the screen: aspect ratios 1:2 to
// 2:1, sizes within +-40% of the mean, one in ten three times the mean area (a focused
// instrument among context), anchors uniform over the screen.
inline std::vector<SpringInstrument> random_instruments(std::size_t n, float fill,
                                                        std::uint32_t seed, glm::vec2 screen) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> aspect(0.5f, 2.0f), unit(0.0f, 1.0f), scale(0.6f, 1.4f);
    std::vector<SpringInstrument> out(n);
    std::vector<float> weight(n);
    double total = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        weight[i] = scale(rng) * (i % 10 == 3 ? 3.0f : 1.0f);
        total += weight[i];
    }
    const double per_weight = fill * screen.x * screen.y / total;
    for (std::size_t i = 0; i < n; ++i) {
        const float a = aspect(rng);
        const float area = static_cast<float>(weight[i] * per_weight);
        out[i].size = {std::sqrt(area * a), std::sqrt(area / a)};
        out[i].target = {unit(rng) * screen.x, unit(rng) * screen.y};
    }
    return out;
}

// Pairs of shown rectangles that overlap by more than a thousandth of a pixel.
inline std::size_t shown_overlaps(const SpringSolver& solver) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < solver.size(); ++i)
        for (std::size_t j = i + 1; j < solver.size(); ++j) {
            const Rect a = solver.rect(i), b = solver.rect(j);
            const float w = std::min(a.right(), b.right()) - std::max(a.x, b.x);
            const float h = std::min(a.bottom(), b.bottom()) - std::max(a.y, b.y);
            if (w > 1e-3f && h > 1e-3f) ++n;
        }
    return n;
}

}  // namespace fovea::layouts::testing
