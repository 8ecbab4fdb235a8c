#include "instruments/sdof/box_filter.h"

#include <algorithm>
#include <cmath>

#include "instruments/sdof/detail/box_kernels.h"

namespace fovea::instruments::sdof {

namespace {
// Sum of i^2 over the inner taps -k..k.
double inner_moment(int k) {
    return k * (k + 1.0) * (2.0 * k + 1.0) / 3.0;
}
}  // namespace

BoxKernel BoxKernel::of_size(float n) {
    if (!(n > 1.0f)) return {};
    BoxKernel k;
    k.radius = static_cast<int>(std::floor((n - 1.0f) / 2.0f));
    k.edge = (n - (2.0f * k.radius + 1.0f)) / 2.0f;
    if (k.edge >= 1.0f) ++k.radius, k.edge = 0.0f;  // rounding at an odd size
    k.edge = std::max(k.edge, 0.0f);
    return k;
}

double BoxKernel::variance() const {
    const double k1 = radius + 1.0;
    return (inner_moment(radius) + 2.0 * edge * k1 * k1) / size();
}

BoxKernel pass_kernel_for_variance(double variance, int passes) {
    if (passes <= 0 || !(variance > 0.0)) return {};
    const double v = variance / passes;
    // The largest odd box (edge 0) not wider than v: k (k + 1) / 3 <= v.
    int k = static_cast<int>(std::floor((-1.0 + std::sqrt(1.0 + 12.0 * v)) / 2.0));
    while (k > 0 && k * (k + 1.0) / 3.0 > v) --k;
    while ((k + 1.0) * (k + 2.0) / 3.0 <= v) ++k;
    // Solve (inner_moment(k) + 2 a (k+1)^2) / (2k + 1 + 2a) = v for the edge weight a.
    const double k1 = k + 1.0;
    const double a = (v * (2.0 * k + 1.0) - inner_moment(k)) / (2.0 * (k1 * k1 - v));
    BoxKernel out;
    out.radius = k;
    out.edge = static_cast<float>(std::clamp(a, 0.0, 1.0));
    if (out.edge >= 1.0f) ++out.radius, out.edge = 0.0f;
    return out;
}

BoxKernel pass_kernel(float b, int passes) {
    const BoxKernel single = BoxKernel::of_size(b);
    if (passes == 1 || single.identity()) return single;
    return pass_kernel_for_variance(single.variance(), passes);
}

void blur_rows(RgbaView image, const BoxKernel& kernel, int passes) {
    const detail::FixedKernel k = detail::fixed(kernel);
    detail::LineScratch scratch;
    for (int y = 0; y < image.height; y += detail::kStripPixels)
        scratch.blur_band(image.row(y), image.stride,
                          std::min(detail::kStripPixels, image.height - y), image.width, k, passes);
}

void blur_columns(RgbaView image, const BoxKernel& kernel, int passes) {
    const detail::FixedKernel k = detail::fixed(kernel);
    detail::LineScratch scratch;
    for (int x = 0; x < image.width; x += detail::kStripPixels)
        scratch.blur_strip(image.at(x, 0), image.stride, image.height,
                           std::min(detail::kStripPixels, image.width - x), k, passes);
}

void blur(RgbaView image, float b, int passes) {
    const BoxKernel k = pass_kernel(b, passes);
    blur_rows(image, k, passes);
    blur_columns(image, k, passes);
}

}  // namespace fovea::instruments::sdof
