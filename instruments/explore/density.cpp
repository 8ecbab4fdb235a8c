#include "instruments/explore/density.h"

namespace fovea::instruments::explore {

DensityShade::DensityShade(const PlotStyle& style, float context_ref, float focus_ref)
    : style_(style),
      context_scale_(1.0f / std::max(1.0f, context_ref)),
      focus_scale_(1.0f / std::max(1.0f, focus_ref)),
      focus_min_(std::clamp(style.focus_min_opacity, 0.0f, 1.0f)) {
    fill(context_table_, context_ref);
    fill(focus_table_, focus_ref);
    auto set = [](float* out, Rgb c) { out[0] = c.r, out[1] = c.g, out[2] = c.b; };
    set(bg_, style.background);
    set(ctx_, style.context);
    set(sparse_, style.focus_sparse);
    set(dense_, style.focus_dense);
}

void DensityShade::fill(Table& table, float reference) {
    const double ref = std::max(1.0f, reference);
    for (int i = 0; i <= kTable; ++i) {
        const double s = static_cast<double>(i) / (kTable - 1);
        table[static_cast<std::size_t>(i)] =
            static_cast<float>(std::min(1.0, std::log1p(s * s * ref) / std::log1p(ref)));
    }
}

}  // namespace fovea::instruments::explore
