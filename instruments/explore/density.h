#pragma once
// Density to colour (the accumulation buffers' tone map), shared by the plot and the
// scatterplot. Overdraw reads as density (DOI-based opacity of semi-transparent lines
// drawn over each other, thesis 1.4.1 and 5.2.2): context lines add up to grey whose
// opacity grows with the logarithm of the line count through a pixel (a single line
// faint, the densest about `context_opacity`). Focus is mapped the same way, from
// `focus_min_opacity` for one whole line of DOI 1 (so that a single focused line among
// few items stands out clearly) to opaque at the densest focus, and from the sparse to
// the dense focus colour: a brush selecting a large share of 10^6 items keeps its
// structure instead of covering the plot in one opaque blue. A line of lower DOI or
// partial coverage is that much more transparent. References scale with the data, so
// a thousand and a million items both use the whole range. Any thread.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "instruments/explore/image.h"

namespace fovea::instruments::explore {

class DensityShade {
  public:
    // `context_ref` and `focus_ref`: the densities that reach the full tone.
    DensityShade(const PlotStyle& style, float context_ref, float focus_ref);

    // Writes the opaque colour of a pixel with these densities.
    void shade(float context, float focus, std::uint8_t* rgba) const {
        if (!(context > 0.0f) && !(focus > 0.0f)) {
            rgba[0] = bg_[0], rgba[1] = bg_[1], rgba[2] = bg_[2], rgba[3] = 255;
            return;
        }
        float c[3] = {bg_[0], bg_[1], bg_[2]};
        if (context > 0.0f) {
            const float a = style_.context_opacity * tone(context_table_, context * context_scale_);
            for (int k = 0; k < 3; ++k) c[k] += (ctx_[k] - c[k]) * a;
        }
        if (focus > 0.0f) {
            const float l = tone(focus_table_, focus * focus_scale_);
            const float a = std::min(1.0f, focus) * (focus_min_ + (1.0f - focus_min_) * l);
            for (int k = 0; k < 3; ++k) {
                const float f = sparse_[k] + (dense_[k] - sparse_[k]) * l;
                c[k] += (f - c[k]) * a;
            }
        }
        for (int k = 0; k < 3; ++k)
            rgba[k] = static_cast<std::uint8_t>(std::clamp(c[k] + 0.5f, 0.0f, 255.0f));
        rgba[3] = 255;
    }

  private:
    // log(1 + d) / log(1 + ref) for d = x * ref, x in [0, 1] (1 above), from a table
    // indexed by sqrt(x): fine steps where the logarithm is steep.
    static constexpr int kTable = 1024;
    using Table = std::array<float, kTable + 1>;
    static float tone(const Table& table, float x) {
        if (x >= 1.0f) return 1.0f;
        const float s = std::sqrt(x) * (kTable - 1);
        const int i = static_cast<int>(s);
        const float f = s - static_cast<float>(i);
        return table[i] + (table[i + 1] - table[i]) * f;
    }
    static void fill(Table& table, float ref);
    PlotStyle style_;
    float context_scale_, focus_scale_, focus_min_;
    Table context_table_{}, focus_table_{};
    float bg_[3], ctx_[3], sparse_[3], dense_[3];
};

}  // namespace fovea::instruments::explore
