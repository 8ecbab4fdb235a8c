#include "instruments/sdof/box_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace fovea::instruments::sdof {
namespace {

// The generalised box of thesis Fig. 6.6 (right), written from its definition, not
// from the implementation: 2k + 1 taps of 1 and two edge taps of the fractional
// remainder, divided by the size.
std::vector<double> reference_box(double n) {
    const int k = static_cast<int>(std::floor((n - 1.0) / 2.0));
    const double a = (n - (2 * k + 1)) / 2.0;
    std::vector<double> w(2 * k + 3, 1.0 / n);
    w.front() = w.back() = a / n;
    return w;
}

std::vector<double> convolve(const std::vector<double>& signal, const std::vector<double>& kernel) {
    const int half = static_cast<int>(kernel.size()) / 2;
    std::vector<double> out(signal.size(), 0.0);
    for (std::size_t x = 0; x < signal.size(); ++x)
        for (std::size_t i = 0; i < kernel.size(); ++i) {
            const long src = static_cast<long>(x) + static_cast<long>(i) - half;
            if (src >= 0 && src < static_cast<long>(signal.size()))
                out[x] += signal[src] * kernel[i];
        }
    return out;
}

// A vertical white line at x = centre: blurring rows turns every row into the
// impulse response. Opaque white, so all four channels carry it.
RgbaImage vertical_line(int width, int height, int centre) {
    RgbaImage img(width, height);
    for (int y = 0; y < height; ++y)
        for (int c = 0; c < 4; ++c) img.at(centre, y)[c] = 255;
    return img;
}

std::vector<double> row_profile(const RgbaImage& img, int y, int channel = 3) {
    std::vector<double> p(img.width());
    for (int x = 0; x < img.width(); ++x) p[x] = img.at(x, y)[channel];
    return p;
}

std::vector<double> impulse(int width, int centre) {
    std::vector<double> s(width, 0.0);
    s[centre] = 255.0;
    return s;
}

double variance_of(const std::vector<double>& p) {
    const double mass = std::accumulate(p.begin(), p.end(), 0.0);
    double mean = 0.0, var = 0.0;
    for (std::size_t x = 0; x < p.size(); ++x) mean += x * p[x] / mass;
    for (std::size_t x = 0; x < p.size(); ++x) var += (x - mean) * (x - mean) * p[x] / mass;
    return var;
}

void expect_profile(const std::vector<double>& got, const std::vector<double>& want,
                    double tolerance) {
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t x = 0; x < got.size(); ++x)
        EXPECT_NEAR(got[x], want[x], tolerance) << "at x = " << x;
}

TEST(BoxKernel, SizesSplitIntoInnerTapsAndFractionalEdges) {
    EXPECT_TRUE(BoxKernel::of_size(1.0f).identity());
    EXPECT_TRUE(BoxKernel::of_size(0.3f).identity());
    EXPECT_TRUE(BoxKernel::of_size(std::nanf("")).identity());
    const BoxKernel five = BoxKernel::of_size(5.0f);
    EXPECT_EQ(five.radius, 2);
    EXPECT_FLOAT_EQ(five.edge, 0.0f);
    EXPECT_EQ(five.reach(), 2);
    const BoxKernel four = BoxKernel::of_size(4.0f);
    EXPECT_EQ(four.radius, 1);
    EXPECT_FLOAT_EQ(four.edge, 0.5f);
    EXPECT_EQ(four.reach(), 2);
    EXPECT_FLOAT_EQ(BoxKernel::of_size(6.3f).size(), 6.3f);
    EXPECT_NEAR(BoxKernel::of_size(5.0f).variance(), 2.0, 1e-12);  // (5^2 - 1) / 12
}

TEST(BoxFilter, ImpulseThroughOnePassIsABox) {
    for (float n : {3.0f, 9.0f, 4.5f, 7.25f}) {
        auto img = vertical_line(64, 4, 32);
        blur_rows(img.view(), BoxKernel::of_size(n), 1);
        const auto want = convolve(impulse(64, 32), reference_box(n));
        expect_profile(row_profile(img, 2), want, 0.75);
        // Flat top: every inner tap gets the same share.
        if (n == 9.0f) {
            for (int x = 28; x <= 36; ++x) EXPECT_EQ(img.at(x, 1)[3], img.at(32, 1)[3]) << x;
        }
    }
}

TEST(BoxFilter, ImpulseThroughTwoPassesIsATriangle) {
    auto img = vertical_line(64, 4, 32);
    blur_rows(img.view(), BoxKernel::of_size(9.0f), 2);
    const auto box = reference_box(9.0);
    const auto want = convolve(convolve(impulse(64, 32), box), box);
    const auto got = row_profile(img, 0);
    expect_profile(got, want, 0.75);
    // The triangle (9 - |d|) * 255 / 81: a straight rise to the peak and back.
    for (int d = -8; d <= 8; ++d)
        EXPECT_NEAR(got[32 + d], (9 - std::abs(d)) * 255.0 / 81.0, 0.75) << d;
    EXPECT_EQ(got[32 - 9], 0.0);
    EXPECT_EQ(got[32 + 9], 0.0);
}

TEST(BoxFilter, ImpulseThroughThreePassesIsPiecewiseQuadratic) {
    auto img = vertical_line(80, 4, 40);
    blur_rows(img.view(), BoxKernel::of_size(9.0f), 3);
    const auto box = reference_box(9.0);
    const auto want = convolve(convolve(convolve(impulse(80, 40), box), box), box);
    const auto got = row_profile(img, 3);
    expect_profile(got, want, 0.75);
    // Quadratic pieces: second differences are constant within each of the three pieces
    // (outer pieces +1/729 per step squared, the middle -2/729, times 255).
    const double unit = 255.0 / 729.0;
    for (int x = 40 - 12; x <= 40 - 6; ++x)
        EXPECT_NEAR(want[x + 1] - 2 * want[x] + want[x - 1], unit, 1e-9);
    for (int x = 40 - 3; x <= 40 + 3; ++x)
        EXPECT_NEAR(want[x + 1] - 2 * want[x] + want[x - 1], -2 * unit, 1e-9);
    EXPECT_EQ(got[40 - 13], 0.0);  // support 3 * 9 - 2 = 25 pixels
    EXPECT_EQ(got[40 + 13], 0.0);
    EXPECT_GT(got[40 - 10], 0.0);
}

TEST(BoxFilter, ColumnsGiveTheSameProfileAsRows) {
    RgbaImage img(4, 64);
    for (int x = 0; x < 4; ++x)
        for (int c = 0; c < 4; ++c) img.at(x, 30)[c] = 255;
    blur_columns(img.view(), BoxKernel::of_size(6.5f), 3);
    auto line = vertical_line(64, 1, 30);
    blur_rows(line.view(), BoxKernel::of_size(6.5f), 3);
    for (int y = 0; y < 64; ++y) EXPECT_EQ(img.at(2, y)[3], line.at(y, 0)[3]) << y;
}

TEST(BoxFilter, NonIntegerSizesInterpolateBetweenTheNeighbouringIntegerSizes) {
    // n K(n) is linear in n between integer sizes, so the unnormalised responses blend.
    for (float n : {4.25f, 4.5f, 5.5f, 7.8f}) {
        const int j = static_cast<int>(std::floor(n));
        auto at = [](float size) {
            auto img = vertical_line(64, 1, 32);
            blur_rows(img.view(), BoxKernel::of_size(size), 1);
            return row_profile(img, 0);
        };
        const auto lo = at(static_cast<float>(j)), hi = at(static_cast<float>(j + 1)), mid = at(n);
        for (int x = 0; x < 64; ++x) {
            const double blend = ((j + 1 - n) * j * lo[x] + (n - j) * (j + 1) * hi[x]) / n;
            EXPECT_NEAR(mid[x], blend, 1.0) << "size " << n << " at " << x;
        }
    }
}

TEST(BoxFilter, SpreadGrowsSmoothlyWithFractionalBlur) {
    double previous = 0.0;
    for (float b = 2.0f; b <= 8.0f; b += 0.25f) {
        auto img = vertical_line(96, 64, 48);
        blur(img.view(), b, 3);
        const double v = variance_of(row_profile(img, 32));
        EXPECT_GT(v, previous) << "b = " << b;
        previous = v;
    }
}

TEST(BoxFilter, ThreePassesSpreadAsFarAsOneBoxOfSizeB) {
    for (float b : {3.0f, 5.5f, 9.0f, 14.0f, 23.5f}) {
        const BoxKernel per_pass = pass_kernel(b, 3);
        EXPECT_NEAR(3.0 * per_pass.variance(), BoxKernel::of_size(b).variance(), 1e-4) << b;
        // A bar 5 pixels wide (variance 2) carries enough mass that 8-bit rounding of
        // the tails barely moves the measured spread.
        RgbaImage img(128, 1);
        for (int x = 62; x <= 66; ++x)
            for (int c = 0; c < 4; ++c) img.at(x, 0)[c] = 255;
        blur_rows(img.view(), per_pass, 3);
        const double want = 2.0 + BoxKernel::of_size(b).variance();
        EXPECT_NEAR(variance_of(row_profile(img, 0)), want, 0.03 * want) << b;
    }
}

TEST(BoxFilter, SizeOneOrLessLeavesTheImageUntouched) {
    std::mt19937 rng(3);
    RgbaImage img(37, 23);
    for (int y = 0; y < 23; ++y)
        for (int x = 0; x < 37; ++x) {
            const auto a = static_cast<std::uint8_t>(rng());
            img.at(x, y)[3] = a;
            for (int c = 0; c < 3; ++c)
                img.at(x, y)[c] = static_cast<std::uint8_t>(rng() % (a + 1));
        }
    const auto before = img.bytes();
    blur(img.view(), 1.0f, 3);
    blur(img.view(), 0.0f, 3);
    EXPECT_EQ(img.bytes(), before);
}

TEST(BoxFilter, KeepsPremultipliedColourWithinAlphaAndFlatAreasFlat) {
    std::mt19937 rng(5);
    RgbaImage img(90, 70);
    for (int y = 0; y < 70; ++y)
        for (int x = 0; x < 90; ++x) {
            std::uint8_t* p = img.at(x, y);
            const bool inside = x >= 20 && x < 70 && y >= 20 && y < 50;
            p[3] = inside ? 255 : static_cast<std::uint8_t>(rng());
            for (int c = 0; c < 3; ++c)
                p[c] = inside ? 200 : static_cast<std::uint8_t>(rng() % (p[3] + 1));
        }
    blur(img.view(), 5.0f, 3);
    for (int y = 0; y < 70; ++y)
        for (int x = 0; x < 90; ++x)
            for (int c = 0; c < 3; ++c)
                ASSERT_LE(img.at(x, y)[c], img.at(x, y)[3]) << x << "," << y;
    // Deep inside the flat block (farther than the reach of 3 passes) nothing changes.
    for (int y = 30; y < 40; ++y)
        for (int x = 30; x < 60; ++x) {
            EXPECT_NEAR(img.at(x, y)[0], 200, 1);
            EXPECT_NEAR(img.at(x, y)[3], 255, 1);
        }
}

TEST(BoxFilter, WideStripsAndOddSizesAreFilteredEverywhere) {
    // Widths that are not multiples of the 16-pixel strips, and heights not of bands.
    RgbaImage img(53, 41);
    for (int y = 0; y < 41; ++y)
        for (int c = 0; c < 4; ++c) img.at(52, y)[c] = 255;  // the last column
    blur(img.view(), 7.0f, 3);
    auto line = vertical_line(53, 1, 52);
    blur_rows(line.view(), pass_kernel(7.0f, 3), 3);
    // Mid-height rows are a pure row blur (columns of a constant stay constant).
    for (int x = 0; x < 53; ++x) EXPECT_NEAR(img.at(x, 20)[3], line.at(x, 0)[3], 1) << x;
}

}  // namespace
}  // namespace fovea::instruments::sdof
