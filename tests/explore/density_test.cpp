// The focus layer's tone map (density.h; thesis 1.4.1 and 5.2.2: DOI-based opacity of
// semi-transparent lines): a single focused line among few items stands out clearly,
// and a brush selecting a large share of 10^6 items keeps its structure, its sparse and
// dense pixels told apart instead of all opaque in one colour.

#include "instruments/explore/density.h"

#include <array>
#include <cstdint>
#include <cstdlib>

#include <gtest/gtest.h>

namespace fovea::instruments::explore {
namespace {

using Pixel = std::array<std::uint8_t, 4>;

Pixel shade(const DensityShade& s, float context, float focus) {
    Pixel px{};
    s.shade(context, focus, px.data());
    return px;
}

// Sum of the channels' absolute differences: how far apart two pixels look.
int distance(const Pixel& a, const Pixel& b) {
    return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

// References as PlotRenderer computes them: 4 x lines / rows, at least 32.
constexpr float kSmallRef = 32.0f;             // a few thousand items
constexpr float kMillionRef = 4e5f * 4 / 850;  // 40 % of 10^6 items focused, 850 rows

TEST(FocusTone, OneFocusedLineAmongFewItemsIsClearlyVisible) {
    const PlotStyle style;
    const DensityShade s(style, kSmallRef, kSmallRef);
    const Pixel background = shade(s, 0, 0);
    const Pixel context_line = shade(s, 1, 0), focus_line = shade(s, 0, 1);
    // At least the minimum focus opacity of the focus colour over the background ...
    EXPECT_GE(distance(focus_line, background),
              0.45 * distance(Pixel{36, 122, 222, 255}, background));
    // ... and far more than a context line, whose blue it outshines.
    EXPECT_GT(distance(focus_line, background), 3 * distance(context_line, background));
    EXPECT_GT(focus_line[2], focus_line[0] + 60);
}

TEST(FocusTone, ALargeFocusAtAMillionItemsKeepsItsDensities) {
    const PlotStyle style;
    const DensityShade s(style, kMillionRef, kMillionRef);
    // One, ten and a hundred focused lines through a pixel: three clearly different
    // shades (the old map painted all three opaque in nearly the same blue).
    const Pixel one = shade(s, 0, 1), ten = shade(s, 0, 10), hundred = shade(s, 0, 100);
    EXPECT_GT(distance(one, ten), 40);
    EXPECT_GT(distance(ten, hundred), 40);
    // Sparse focus lets the context under it show through: not opaque.
    EXPECT_NE(shade(s, 50, 1), shade(s, 0, 1));
    // The densest focus is opaque in the dense focus colour.
    EXPECT_EQ(shade(s, 50, kMillionRef), (Pixel{168, 224, 255, 255}));
}

TEST(FocusTone, LowerDoiIsMoreTransparent) {
    const PlotStyle style;
    const DensityShade s(style, kSmallRef, kSmallRef);
    const Pixel background = shade(s, 0, 0);
    EXPECT_LT(distance(shade(s, 0, 0.25f), background), distance(shade(s, 0, 1), background));
    EXPECT_GT(distance(shade(s, 0, 0.25f), background), 0);
}

}  // namespace
}  // namespace fovea::instruments::explore
