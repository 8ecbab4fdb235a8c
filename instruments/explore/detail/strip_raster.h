#pragma once
// The parts of PlotRenderer (plot_renderer.h explains the method): the row of each
// item on an axis, binning a strip's segments by their end rows, drawing the bins
// column by column, and the axis histograms. Any thread; callers give each thread its
// own scratch.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "instruments/explore/axes.h"
#include "instruments/explore/density.h"
#include "instruments/explore/geometry.h"

namespace fovea::instruments::explore::detail {

inline constexpr std::uint16_t kNoRow = 0xFFFF;  // a NaN value: no segment

// Row (0 = the plot's top row) of items 0, stride, 2 * stride, ... on an axis; heights
// outside the axis are drawn at its end.
void item_rows(std::span<const double> values, const AxisMap& map, int rows, std::size_t stride,
               std::vector<std::uint16_t>& out);

// The rows of `pixel_rows` (of `rows`) in rows of `coarse` (fewer) covering the same
// height: row r becomes r * coarse / rows.
void coarse_rows(std::span<const std::uint16_t> pixel_rows, int rows, int coarse,
                 std::vector<std::uint16_t>& out);

// One bin (or a band of bins): a segment from row centre y0 at the left axis to y0 + dy
// at the right one (rows), covering half + dhalf * t rows either side of its centre at
// t (0 at the left axis, 1 at the right one) with `ink` spread evenly over them (the
// ink of a 1-pixel line of that slope times its weight).
struct Line {
    float y0, dy, half, dhalf, ink;
};

// Lines field by field, so that a column's spans are computed for many lines at once
// (the compiler's vector loops) before they are added to the column.
class LineSet {
  public:
    std::size_t size() const { return y0_.size(); }
    bool empty() const { return y0_.empty(); }
    Line operator[](std::size_t i) const {
        return Line{y0_[i], dy_[i], half_[i], dhalf_[i], ink_[i]};
    }
    void clear();
    void push_back(const Line& l);
    const float* y0() const { return y0_.data(); }
    const float* dy() const { return dy_.data(); }
    const float* half() const { return half_.data(); }
    const float* dhalf() const { return dhalf_.data(); }
    const float* ink() const { return ink_.data(); }

  private:
    std::vector<float> y0_, dy_, half_, dhalf_, ink_;
};

struct StripLines {
    LineSet context, focus;
};

// Dense bins of one strip (rows x rows per buffer), zero between uses.
struct BinScratch {
    std::vector<float> context, focus;
};

// Grouping of dense bins into bands (Novotny and Hauser 2006: dense regions drawn as
// bands, outliers as lines). A buffer with more than exact_up_to non-empty bins is
// grouped in cells of cell_rows x cell_rows bins; a cell with at least min_lines of them
// is drawn as one band through their weighted mean rows, as high at each axis as their
// rows spread there; the bins of sparser cells (the outliers) stay lines. cell_rows 1:
// every bin is a line.
struct Bands {
    int cell_rows = 1;
    int min_lines = 0;
    std::size_t exact_up_to = 0;
};

// Bins drawn item k (doi index k * stride) by its rows on the left and right axis (of
// `bin_rows`), each with weight `weight` (the items it stands for), then lists the
// non-empty bins as lines for a strip `width_px` wide, in pixel rows: a bin row is
// `row_scale` pixel rows high, and a bin's line is a band that high (1 at full quality).
// `doi` empty: everything is context.
void bin_strip(std::span<const std::uint16_t> left, std::span<const std::uint16_t> right,
               std::span<const float> doi, std::size_t stride, float weight, int bin_rows,
               double row_scale, double width_px, const Bands& bands, BinScratch& scratch,
               StripLines& out);

// Shades columns [c0, c1) of a strip whose axes stand at x_left and x_right into
// `block` (rows x block_width RGBA, column 0 = pixel column block_x0); without
// antialiasing, columns in runs of four (one computed, its spans covering the rows a
// line crosses over the run, shown four times). `column` is scratch of
// 2 * (rows + 2) floats.
void draw_columns(const StripLines& lines, int rows, double x_left, double x_right, int c0, int c1,
                  bool antialiased, const DensityShade& shade, float* column, std::uint8_t* block,
                  int block_x0, int block_width);

struct Histogram {
    std::vector<float> total, focus;  // per bin, bottom bin first
};
void histogram(std::span<const std::uint16_t> rows_of_items, std::span<const float> doi,
               std::size_t stride, float weight, int rows, int bins, Histogram& out);

}  // namespace fovea::instruments::explore::detail
