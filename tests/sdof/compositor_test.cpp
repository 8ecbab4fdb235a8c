#include "instruments/sdof/compositor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "instruments/sdof/box_filter.h"
#include "instruments/sdof/detail/composite_plan.h"

namespace fovea::instruments::sdof {
namespace {

// An opaque tile with a light background, a dark frame and some texture, like a
// sparkline tile: blurring it visibly changes it.
RgbaImage tile(int w, int h, int seed) {
    RgbaImage t(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = t.at(x, y);
            const bool ink =
                x == 0 || y == 0 || x == w - 1 || y == h - 1 || (x * 7 + y * (3 + seed)) % 11 == 0;
            const auto v = static_cast<std::uint8_t>(ink ? 40 + seed % 50 : 210);
            p[0] = v, p[1] = v, p[2] = static_cast<std::uint8_t>(v + 10), p[3] = 255;
        }
    return t;
}

RgbaImage background(int w, int h) {
    RgbaImage f(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            f.at(x, y)[0] = f.at(x, y)[1] = f.at(x, y)[2] = f.at(x, y)[3] = 128;
    return f;
}

bool same_rect(const RgbaImage& a, const RgbaImage& b, int x0, int y0, int w, int h) {
    for (int y = y0; y < y0 + h; ++y)
        if (std::memcmp(a.at(x0, y), b.at(x0, y), static_cast<std::size_t>(w) * 4) != 0)
            return false;
    return true;
}

bool rect_equals_image(const RgbaImage& frame, const RgbaImage& img, int x0, int y0) {
    for (int y = 0; y < img.height(); ++y)
        if (std::memcmp(frame.at(x0, y0 + y), img.at(0, y),
                        static_cast<std::size_t>(img.width()) * 4) != 0)
            return false;
    return true;
}

struct Grid {
    std::vector<RgbaImage> tiles;
    std::vector<Layer> layers;
};

// cols x rows tiles of 40 x 30 pixels, 8 pixels apart, with the given blurs in turn.
Grid grid(int cols, int rows, const std::vector<float>& blurs) {
    Grid g;
    g.tiles.reserve(static_cast<std::size_t>(cols * rows));
    for (int i = 0; i < cols * rows; ++i) g.tiles.push_back(tile(40, 30, i));
    for (int i = 0; i < cols * rows; ++i)
        g.layers.push_back(
            {g.tiles[i].view(), 4 + (i % cols) * 48, 4 + (i / cols) * 38, blurs[i % blurs.size()]});
    return g;
}

TEST(Compositor, SharpItemsStayPixelIdenticalToTheUnblurredRender) {
    Grid g = grid(6, 4, {0.0f, 5.0f, 12.0f, 0.5f, 21.0f, 3.25f, 8.0f});
    auto sharp_layers = g.layers;
    for (auto& l : sharp_layers) l.blur = 0.0f;
    RgbaImage unblurred = background(300, 160), blurred = background(300, 160);
    Compositor c({.threads = 2});
    c.composite(sharp_layers, unblurred.view());
    const auto stats = c.composite(g.layers, blurred.view());
    int sharp = 0, changed = 0;
    for (const auto& l : g.layers) {
        const bool same = same_rect(unblurred, blurred, l.x, l.y, l.pixels.width, l.pixels.height);
        if (l.blur <= 1.0f) {
            EXPECT_TRUE(same) << "sharp tile at " << l.x << "," << l.y;
            ++sharp;
        } else {
            EXPECT_FALSE(same) << "blurred tile at " << l.x << "," << l.y;
            ++changed;
        }
    }
    EXPECT_EQ(stats.sharp, static_cast<std::uint32_t>(sharp));
    EXPECT_EQ(stats.blurred, static_cast<std::uint32_t>(changed));
    // And the unblurred render is the tiles themselves.
    for (std::size_t i = 0; i < g.tiles.size(); ++i)
        EXPECT_TRUE(rect_equals_image(unblurred, g.tiles[i], g.layers[i].x, g.layers[i].y)) << i;
}

TEST(Compositor, ABlurredLayerIsTheBoxFilterOfThatLayer) {
    const RgbaImage t = tile(40, 30, 1);
    for (float b : {4.0f, 6.5f}) {
        RgbaImage frame(120, 100);
        const Layer layer{t.view(), 30, 25, b};
        Compositor c({.threads = 2, .reduce_above = 0.0f});
        c.composite(std::span(&layer, 1), frame.view());
        // The same blur by hand: the tile in a transparent image, filtered in place.
        RgbaImage expected(120, 100);
        for (int y = 0; y < 30; ++y) std::memcpy(expected.at(30, 25 + y), t.at(0, y), 40 * 4);
        blur(expected.view(), b, 3);
        EXPECT_EQ(frame.bytes(), expected.bytes()) << "b = " << b;
    }
}

TEST(Compositor, ResultDoesNotDependOnTheNumberOfThreads) {
    Grid g = grid(7, 5, {0.0f, 2.5f, 6.0f, 11.0f, 17.5f, 30.0f});
    RgbaImage one = background(340, 200), two = background(340, 200), three = background(340, 200);
    Compositor(CompositorConfig{.threads = 1}).composite(g.layers, one.view());
    Compositor(CompositorConfig{.threads = 2}).composite(g.layers, two.view());
    Compositor(CompositorConfig{.threads = 3}).composite(g.layers, three.view());
    EXPECT_EQ(one.bytes(), two.bytes());
    EXPECT_EQ(one.bytes(), three.bytes());
}

TEST(Compositor, LayersOfEqualBlurShareOnePassAsOneImagePlane) {
    const RgbaImage a = tile(40, 30, 2), b = tile(40, 30, 3);
    // Adjacent tiles with equal b: one buffer, and exactly the blur of both together.
    const std::vector<Layer> pair{{a.view(), 20, 20, 6.0f}, {b.view(), 64, 20, 6.0f}};
    RgbaImage frame(140, 80);
    Compositor c({.threads = 2});
    const auto stats = c.composite(pair, frame.view());
    EXPECT_EQ(stats.blurred, 2u);
    EXPECT_EQ(stats.buffers, 1u);
    RgbaImage together(140, 80);
    for (int y = 0; y < 30; ++y) {
        std::memcpy(together.at(20, 20 + y), a.at(0, y), 40 * 4);
        std::memcpy(together.at(64, 20 + y), b.at(0, y), 40 * 4);
    }
    blur(together.view(), 6.0f, 3);
    EXPECT_EQ(frame.bytes(), together.bytes());

    // Different blurs, or equal blurs far apart, are filtered separately.
    const std::vector<Layer> different{{a.view(), 20, 20, 6.0f}, {b.view(), 64, 20, 7.0f}};
    EXPECT_EQ(c.composite(different, frame.view()).buffers, 2u);
    const std::vector<Layer> apart{{a.view(), 0, 0, 6.0f}, {b.view(), 100, 50, 6.0f}};
    RgbaImage big(200, 100);
    EXPECT_EQ(c.composite(apart, big.view()).buffers, 2u);
    // Blurs within 1/16 pixel are the same plane.
    const std::vector<Layer> close{{a.view(), 20, 20, 6.0f}, {b.view(), 64, 20, 6.02f}};
    EXPECT_EQ(c.composite(close, frame.view()).buffers, 1u);
}

TEST(Compositor, SharpItemsAreDrawnOverBlurredOnesAndMoreBlurFurtherBack) {
    const RgbaImage big = tile(60, 60, 4), small = tile(20, 20, 5), mid = tile(30, 30, 6);
    // The sharp one comes first in the list and the most blurred one last: the
    // order of drawing is by blur, not by the list.
    const std::vector<Layer> layers{
        {small.view(), 40, 40, 0.0f}, {mid.view(), 30, 30, 3.0f}, {big.view(), 20, 20, 9.0f}};
    RgbaImage frame = background(120, 120);
    Compositor c;
    c.composite(layers, frame.view());
    EXPECT_TRUE(rect_equals_image(frame, small, 40, 40));
    // Where the mid layer is opaque and far from its edges it hides the big one.
    RgbaImage alone = background(120, 120);
    const Layer mid_only{mid.view(), 30, 30, 3.0f};
    c.composite(std::span(&mid_only, 1), alone.view());
    EXPECT_TRUE(same_rect(frame, alone, 36, 36, 4, 18));
}

TEST(Compositor, ReducedResolutionStaysCloseToTheFullResolutionBlur) {
    RgbaImage bar(12, 60);
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 12; ++x)
            bar.at(x, y)[0] = bar.at(x, y)[1] = bar.at(x, y)[2] = bar.at(x, y)[3] = 255;
    for (float b : {12.0f, 24.0f, 40.0f}) {
        const Layer layer{bar.view(), 94, 40, b};
        RgbaImage full(200, 140), reduced(200, 140);
        const auto full_stats =
            Compositor({.reduce_above = 0.0f}).composite(std::span(&layer, 1), full.view());
        const auto reduced_stats =
            Compositor({.reduce_above = 10.0f}).composite(std::span(&layer, 1), reduced.view());
        EXPECT_EQ(full_stats.reduced, 0u);
        ASSERT_EQ(reduced_stats.reduced, 1u);
        // A quarter of the pixels or fewer, plus a wider margin.
        EXPECT_LT(reduced_stats.pixels_filtered * 5, full_stats.pixels_filtered * 2) << "b = " << b;
        // The profile across the bar at mid height: close everywhere, same spread.
        double max_diff = 0.0, m_full = 0.0, m_reduced = 0.0, v_full = 0.0, v_reduced = 0.0;
        for (int x = 0; x < 200; ++x) {
            const double f = full.at(x, 70)[3], r = reduced.at(x, 70)[3];
            max_diff = std::max(max_diff, std::abs(f - r));
            m_full += f, m_reduced += r;
            v_full += f * (x - 99.5) * (x - 99.5), v_reduced += r * (x - 99.5) * (x - 99.5);
        }
        EXPECT_LE(max_diff, 6.0) << "b = " << b;
        EXPECT_NEAR(m_reduced, m_full, 0.02 * m_full) << "b = " << b;
        EXPECT_NEAR(v_reduced / m_reduced, v_full / m_full, 0.05 * v_full / m_full) << "b = " << b;
    }
}

TEST(Compositor, BlurReachesIntoTheFrameFromLayersJustOutside) {
    const RgbaImage t = tile(10, 10, 7);
    const std::vector<Layer> layers{
        {t.view(), -12, 20, 12.0f},     // outside, but its blur reaches in
        {t.view(), -500, 20, 12.0f},    // far outside
        {t.view(), 60, 20, 0.0f},       // sharp and outside below
        {ConstRgbaView{}, 5, 5, 3.0f},  // nothing to draw
    };
    RgbaImage frame(50, 50);
    RgbaImage small(40, 40);
    const Layer sharp_outside{t.view(), 45, 45, 0.0f};
    const auto stats = Compositor().composite(layers, frame.view());
    EXPECT_EQ(stats.blurred, 1u);
    EXPECT_EQ(stats.outside, 2u);
    EXPECT_EQ(stats.empty, 1u);
    EXPECT_GT(frame.at(0, 25)[3], 0);
    EXPECT_EQ(frame.at(30, 25)[3], 0);
    EXPECT_EQ(Compositor().composite(std::span(&sharp_outside, 1), small.view()).outside, 1u);
}

TEST(Compositor, TransparentPartsOfSharpLayersShowWhatIsBelow) {
    RgbaImage glyph(20, 20);  // a transparent layer with a half-transparent red square
    for (int y = 5; y < 15; ++y)
        for (int x = 5; x < 15; ++x) glyph.at(x, y)[0] = glyph.at(x, y)[3] = 128;
    RgbaImage frame = background(40, 40);
    const Layer layer{glyph.view(), 10, 10, 0.0f};
    Compositor().composite(std::span(&layer, 1), frame.view());
    EXPECT_EQ(frame.at(12, 12)[0], 128);  // untouched background
    // Over: 128 + 128 * (255 - 128) / 255 = 191.75 -> 192 red, 64 green.
    EXPECT_EQ(frame.at(20, 20)[0], 192);
    EXPECT_EQ(frame.at(20, 20)[1], 64);
    EXPECT_EQ(frame.at(20, 20)[3], 192);
}

TEST(CompositePlan, ChoosesResolutionByBlurAndKeepsTheSpread) {
    using detail::blur_setup;
    EXPECT_EQ(blur_setup(8.0f, 3, 10.0f).factor, 1);
    EXPECT_EQ(blur_setup(15.0f, 3, 10.0f).factor, 2);
    EXPECT_EQ(blur_setup(30.0f, 3, 10.0f).factor, 4);
    EXPECT_EQ(blur_setup(300.0f, 3, 10.0f).factor, 8);
    EXPECT_EQ(blur_setup(300.0f, 3, 0.0f).factor, 1);
    // The margin covers what three passes reach.
    const auto s = blur_setup(9.0f, 3, 0.0f);
    EXPECT_EQ(s.margin, 3 * s.kernel.reach());
    EXPECT_EQ(detail::quantise_blur(0.9f), 0.0f);
    EXPECT_EQ(detail::quantise_blur(std::nanf("")), 0.0f);
    EXPECT_EQ(detail::quantise_blur(5.01f), 5.0f);
    EXPECT_EQ(detail::quantise_blur(5.04f), 5.0625f);
    EXPECT_EQ(detail::quantise_blur(1e9f), 256.0f);
}

TEST(Compositor, HugeBlursAreCappedNotAllocatedWithoutBound) {
    const RgbaImage t = tile(20, 20, 8);
    const std::vector<Layer> layers{{t.view(), 40, 40, 1e9f}, {t.view(), 10, 10, 256.0f}};
    RgbaImage frame(100, 100);
    const auto stats = Compositor().composite(layers, frame.view());
    EXPECT_EQ(stats.buffers, 1u);  // both at 256: one plane
    EXPECT_EQ(stats.reduced, 1u);
    EXPECT_LT(stats.pixels_filtered, 40'000u);
    EXPECT_GT(frame.at(50, 50)[3], 0);  // faint, but there
}

}  // namespace
}  // namespace fovea::instruments::sdof
