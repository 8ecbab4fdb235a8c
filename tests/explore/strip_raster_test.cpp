// The full-quality frame's bands (detail/strip_raster.h, issue #22 item 5): a strip of
// many items drawn with dense cells as bands against the same strip drawn with every
// bin as its own line.
#include "instruments/explore/detail/strip_raster.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace fovea::instruments::explore::detail {
namespace {

constexpr int kRows = 200, kWidth = 120;
constexpr Bands kBands{.cell_rows = 8, .min_lines = 8, .exact_up_to = 0};

// The left and right rows of 100 k items of two noisy waves (as the bench's signals).
struct StripItems {
    std::vector<std::uint16_t> left, right;
};
StripItems noisy_waves() {
    StripItems s;
    std::uint32_t seed = 99;
    auto noise = [&seed] {
        seed = seed * 1664525u + 1013904223u;
        return static_cast<double>(seed >> 8) / static_cast<double>(1u << 24) - 0.5;
    };
    auto row = [](double h) {
        return static_cast<std::uint16_t>(
            std::clamp(std::floor((1.0 - h) * kRows), 0.0, static_cast<double>(kRows - 1)));
    };
    for (int i = 0; i < 100'000; ++i) {
        const double t = i * 1e-4;
        s.left.push_back(row(0.5 + 0.4 * std::sin(t) + 0.05 * noise()));
        s.right.push_back(
            row(0.5 + 0.3 * std::sin(1.7 * t + 1) + 0.1 * std::sin(13 * t) + 0.05 * noise()));
    }
    return s;
}

std::vector<std::uint8_t> draw(const StripLines& lines) {
    const DensityShade shade(PlotStyle{}, 400.0f, 400.0f);
    std::vector<float> column(2 * (kRows + 2));
    std::vector<std::uint8_t> rgba(static_cast<std::size_t>(kWidth) * kRows * 4);
    draw_columns(lines, kRows, 0.0, kWidth, 0, kWidth, true, shade, column.data(), rgba.data(), 0,
                 kWidth);
    return rgba;
}

StripLines bin(const StripItems& s, const Bands& bands) {
    BinScratch scratch;
    StripLines lines;
    bin_strip(s.left, s.right, {}, 1, 1.0f, kRows, 1.0, kWidth, bands, scratch, lines);
    return lines;
}

TEST(StripBands, DenseCellsAreFewBandsWithThePictureOfTheirLines) {
    const StripItems items = noisy_waves();
    const StripLines exact = bin(items, Bands{}), banded = bin(items, kBands);
    // Every dense cell is one band: far fewer lines than bins, never more than the
    // cells hold (one band, or up to 7 outlier lines, per cell).
    const std::size_t cells = (kRows / 8) * (kRows / 8);
    EXPECT_GT(exact.context.size(), 8 * cells / 2);
    EXPECT_LT(banded.context.size(), exact.context.size() / 4);
    EXPECT_LE(banded.context.size(), 7 * cells);
    // The same picture within the golden images' volume tolerance (24 levels on at most
    // 0.5 % of the pixels, a mean difference of at most one level).
    const std::vector<std::uint8_t> a = draw(exact), b = draw(banded);
    std::size_t far = 0;
    double sum = 0;
    for (std::size_t p = 0; p < a.size(); p += 4) {
        int most = 0;
        for (int k = 0; k < 3; ++k) {
            const int d = std::abs(a[p + k] - b[p + k]);
            most = std::max(most, d);
            sum += d;
        }
        far += most > 24;
    }
    const double pixels = static_cast<double>(a.size() / 4);
    EXPECT_LE(static_cast<double>(far) / pixels, 0.005);
    EXPECT_LE(sum / (3 * pixels), 1.0);
}

TEST(StripBands, ABundleFromOneRowStaysPointedAtItsAxis) {
    // 64 lines from left row 100 to right rows 96..103: one cell, one band; at the left
    // axis it is a line's height, not the cell's.
    StripItems s;
    for (int b = 0; b < 8; ++b)
        for (int k = 0; k < 8; ++k) s.left.push_back(100), s.right.push_back(96 + b);
    const StripLines lines = bin(s, kBands);
    ASSERT_EQ(lines.context.size(), 1u);
    const Line& band = lines.context[0];
    EXPECT_NEAR(band.y0, 100.5f, 1e-4f);
    EXPECT_NEAR(band.half, 0.5f, 0.05f);              // 1 row high (+ its slope) at the left
    EXPECT_NEAR(band.half + band.dhalf, 4.0f, 0.1f);  // 8 rows at the right
    EXPECT_NEAR(band.ink, 64.0f, 0.1f);
}

TEST(StripBands, SparseCellsKeepTheirOutlierLines) {
    // Seven lines in one cell (fewer than min_lines): drawn as they are.
    StripItems s;
    for (int b = 0; b < 7; ++b) s.left.push_back(10), s.right.push_back(150 + b);
    EXPECT_EQ(bin(s, kBands).context.size(), 7u);
}

// The span loops run 256 lines at a time and give a line outside the column's rows steps
// of 0 at clamped rows: more than a chunk of such lines above and below the plot leave
// every pixel as the background, and the one line across row 50 shades that row alone.
TEST(StripSpans, LinesOutsideTheRowsLeaveTheBackgroundAndALineInsideItsRow) {
    StripLines lines;
    for (int i = 0; i < 300; ++i) {
        lines.context.push_back({-100.0f - static_cast<float>(i), 0.0f, 0.5f, 0.0f, 1.0f});
        lines.context.push_back({kRows + 100.0f + static_cast<float>(i), 0.0f, 0.5f, 0.0f, 1.0f});
    }
    lines.context.push_back({50.5f, 0.0f, 0.5f, 0.0f, 1.0f});
    const PlotStyle style;
    const DensityShade shade(style, 400.0f, 400.0f);
    for (const bool antialiased : {true, false}) {
        std::vector<float> column(2 * (kRows + 2));
        std::vector<std::uint8_t> rgba(static_cast<std::size_t>(kWidth) * kRows * 4);
        draw_columns(lines, kRows, 0.0, kWidth, 0, kWidth, antialiased, shade, column.data(),
                     rgba.data(), 0, kWidth);
        for (int r = 0; r < kRows; ++r)
            for (int c = 0; c < kWidth; ++c) {
                const std::uint8_t* px =
                    rgba.data() + (static_cast<std::size_t>(r) * kWidth + c) * 4;
                const bool background = px[0] == style.background.r &&
                                        px[1] == style.background.g && px[2] == style.background.b;
                ASSERT_EQ(background, r != 50) << "row " << r << " column " << c
                                               << (antialiased ? " antialiased" : " preview");
            }
    }
}

// The preview shows one computed column for several (strip_raster.cpp:
// kPreviewColumnStep): a steep line (4 rows per column) covers, in each, the rows it
// crosses over the whole run, so it stays one unbroken stroke from column to column.
TEST(StripSpans, APreviewsSteepLineStaysUnbroken) {
    constexpr float slope = 4.0f;
    StripLines lines;
    lines.context.push_back(
        {0.0f, slope * kWidth, 0.5f * (1.0f + slope), 0.0f, std::sqrt(1.0f + slope * slope)});
    const PlotStyle style;
    const DensityShade shade(style, 1.0f, 1.0f);
    std::vector<float> column(2 * (kRows + 2));
    std::vector<std::uint8_t> rgba(static_cast<std::size_t>(kWidth) * kRows * 4);
    draw_columns(lines, kRows, 0.0, kWidth, 0, kWidth, false, shade, column.data(), rgba.data(), 0,
                 kWidth);
    // The rows shaded in column c: first and last (contiguous between them).
    auto shaded = [&](int c) {
        int first = -1, last = -1;
        for (int r = 0; r < kRows; ++r) {
            const std::uint8_t* px = rgba.data() + (static_cast<std::size_t>(r) * kWidth + c) * 4;
            if (px[0] == style.background.r && px[1] == style.background.g &&
                px[2] == style.background.b)
                continue;
            EXPECT_TRUE(first < 0 || last == r - 1) << "a gap in column " << c << " at row " << r;
            if (first < 0) first = r;
            last = r;
        }
        return std::pair{first, last};
    };
    // Columns the line crosses inside the rows (it leaves them at column 50).
    for (int c = 0; c + 1 < 46; ++c) {
        const auto [first, last] = shaded(c);
        const auto [next_first, next_last] = shaded(c + 1);
        ASSERT_GE(first, 0) << "column " << c << " is empty";
        EXPECT_LE(next_first, last + 1) << "a break between columns " << c << " and " << c + 1;
        EXPECT_GE(next_last, last) << c;
    }
}

// The preview's bins from its pixel rows: row r of 826 is bin r * 103 / 826; no row stays
// no row.
TEST(CoarseRows, PixelRowsBecomeTheBinsOfTheSameHeight) {
    const std::vector<std::uint16_t> pixel{0, 7, 9, 412, 825, kNoRow};
    std::vector<std::uint16_t> bins;
    coarse_rows(pixel, 826, 103, bins);
    EXPECT_EQ(bins, (std::vector<std::uint16_t>{0, 0, 1, 51, 102, kNoRow}));
}

}  // namespace
}  // namespace fovea::instruments::explore::detail
