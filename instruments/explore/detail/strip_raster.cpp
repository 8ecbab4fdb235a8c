#include "instruments/explore/detail/strip_raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace fovea::instruments::explore::detail {

void item_rows(std::span<const double> values, const AxisMap& map, int rows, std::size_t stride,
               std::vector<std::uint16_t>& out) {
    const std::size_t n = (values.size() + stride - 1) / stride;
    out.resize(n);
    // Row of height h: floor((1 - h) * rows), clamped to the axis.
    const double k = -map.gain * rows, o = (1.0 - map.offset) * rows;
    const double last = rows - 1;
    for (std::size_t i = 0; i < n; ++i) {
        const double v = values[i * stride];
        if (std::isnan(v)) {
            out[i] = kNoRow;
            continue;
        }
        const double r = std::clamp(std::floor(o + k * v), 0.0, last);
        out[i] = static_cast<std::uint16_t>(r);
    }
}

namespace {

// A band centred on rows ya and yb, h_a rows high at the left axis and h_b at the right
// one, covers its height + |slope| rows of a column with the ink of a 1-pixel line of
// that slope (times its weight) spread evenly over them.
Line band(float ya, float yb, float h_a, float h_b, float w, float inv_width) {
    const float dy = yb - ya;
    const float slope = std::abs(dy) * inv_width;  // pixel rows per column
    return Line{ya, dy, 0.5f * (h_a + slope), 0.5f * (h_b - h_a),
                w * std::sqrt(1.0f + slope * slope)};
}

// The non-empty bins (weight above min_w) of cell [a0, a1) x [b0, b1) of `w` (rows x
// rows) as lines, or as one band when the cell holds at least bands.min_lines of them.
void list_cell(const float* w, int rows, float min_w, int a0, int a1, int b0, int b1,
               const Bands& bands, float scale, float inv_width, std::vector<Line>& out) {
    if (bands.cell_rows > 1) {
        int count = 0;
        double sum = 0, sa = 0, sb = 0, saa = 0, sbb = 0;
        for (int a = a0; a < a1; ++a)
            for (int b = b0; b < b1; ++b) {
                const double x = w[static_cast<std::size_t>(a) * rows + b];
                if (!(x > min_w)) continue;
                ++count, sum += x, sa += x * a, sb += x * b, saa += x * a * a, sbb += x * b * b;
            }
        if (count >= bands.min_lines) {
            // Centred on the weighted mean rows, as high at each axis as the rows there
            // spread: n rows evenly filled have variance (n^2 - 1) / 12.
            const double ma = sa / sum, mb = sb / sum;
            const double va = std::max(0.0, saa / sum - ma * ma),
                         vb = std::max(0.0, sbb / sum - mb * mb);
            out.push_back(band(static_cast<float>(ma + 0.5) * scale,
                               static_cast<float>(mb + 0.5) * scale,
                               static_cast<float>(std::sqrt(12.0 * va + 1.0)) * scale,
                               static_cast<float>(std::sqrt(12.0 * vb + 1.0)) * scale,
                               static_cast<float>(sum), inv_width));
            return;
        }
    }
    for (int a = a0; a < a1; ++a)
        for (int b = b0; b < b1; ++b) {
            const float x = w[static_cast<std::size_t>(a) * rows + b];
            if (x > min_w)
                out.push_back(band((static_cast<float>(a) + 0.5f) * scale,
                                   (static_cast<float>(b) + 0.5f) * scale, scale, scale, x,
                                   inv_width));
        }
}

// Lists the bins of one buffer (rows x rows) as lines and zeroes it.
void list_lines(float* w, int rows, float min_w, const Bands& bands, float scale, float inv_width,
                std::vector<Line>& out) {
    out.clear();
    const std::size_t cells = static_cast<std::size_t>(rows) * static_cast<std::size_t>(rows);
    // Bands only where exact lines would cost more than the budget.
    const auto lines = static_cast<std::size_t>(
        std::count_if(w, w + cells, [min_w](float x) { return x > min_w; }));
    const Bands used = lines > bands.exact_up_to ? bands : Bands{};
    const int cell = std::max(1, used.cell_rows);
    for (int a0 = 0; a0 < rows; a0 += cell)
        for (int b0 = 0; b0 < rows; b0 += cell)
            list_cell(w, rows, min_w, a0, std::min(rows, a0 + cell), b0, std::min(rows, b0 + cell),
                      used, scale, inv_width, out);
    std::fill(w, w + cells, 0.0f);
}

}  // namespace

void bin_strip(std::span<const std::uint16_t> left, std::span<const std::uint16_t> right,
               std::span<const float> doi, std::size_t stride, float weight, int rows,
               double row_scale, double width_px, const Bands& bands, BinScratch& scratch,
               StripLines& out) {
    const std::size_t cells = static_cast<std::size_t>(rows) * static_cast<std::size_t>(rows);
    if (scratch.context.size() < cells) {
        scratch.context.assign(cells, 0.0f);
        scratch.focus.assign(cells, 0.0f);
    }
    float* ctx = scratch.context.data();
    float* foc = scratch.focus.data();
    const std::size_t n = std::min(left.size(), right.size());
    if (doi.empty()) {
        for (std::size_t k = 0; k < n; ++k)
            if (left[k] != kNoRow && right[k] != kNoRow)
                ctx[static_cast<std::size_t>(left[k]) * rows + right[k]] += weight;
    } else {
        for (std::size_t k = 0; k < n; ++k) {
            if (left[k] == kNoRow || right[k] == kNoRow) continue;
            const std::size_t cell = static_cast<std::size_t>(left[k]) * rows + right[k];
            const float d = doi[k * stride] * weight;
            ctx[cell] += weight - d;
            foc[cell] += d;
        }
    }
    const float inv_width = static_cast<float>(1.0 / std::max(1.0, width_px));
    const float scale = static_cast<float>(row_scale);
    // Context weights of focus-only bins are rounding residue: not a line.
    list_lines(ctx, rows, 1e-4f * weight, bands, scale, inv_width, out.context);
    list_lines(foc, rows, 0.0f, bands, scale, inv_width, out.focus);
}

namespace {

// Adds one line's coverage in a column to the step buffer `steps` (rows + 2 entries;
// its prefix sum is the coverage per row). Antialiased: the covered span [lo, hi] with
// fractional ends; otherwise the whole rows whose centres it covers.
inline void add_span(float* steps, int rows, float t, const Line& l, bool antialiased) {
    const float y = l.y0 + l.dy * t, half = l.half + l.dhalf * t;
    const float cover = l.ink / (2.0f * half);
    float lo = y - half, hi = y + half;
    if (hi <= 0.0f || lo >= static_cast<float>(rows)) return;
    if (antialiased) {
        lo = std::max(lo, 0.0f);
        hi = std::min(hi, static_cast<float>(rows));
        const int k0 = static_cast<int>(lo), k1 = static_cast<int>(hi);
        const float f0 = lo - static_cast<float>(k0), f1 = hi - static_cast<float>(k1);
        steps[k0] += cover * (1.0f - f0);
        steps[k0 + 1] += cover * f0;
        steps[k1] -= cover * (1.0f - f1);
        steps[k1 + 1] -= cover * f1;
        return;
    }
    int k0 = static_cast<int>(std::floor(lo + 0.5f)), k1 = static_cast<int>(std::floor(hi - 0.5f));
    k0 = std::clamp(k0, 0, rows - 1);
    k1 = std::clamp(std::max(k1, k0), 0, rows - 1);
    // The same ink over whole rows.
    const float per_row = cover * (hi - lo) / static_cast<float>(k1 - k0 + 1);
    steps[k0] += per_row;
    steps[k1 + 1] -= per_row;
}

}  // namespace

void draw_columns(const StripLines& lines, int rows, double x_left, double x_right, int c0, int c1,
                  bool antialiased, const DensityShade& shade, float* column, std::uint8_t* block,
                  int block_x0, int block_width) {
    float* ctx = column;
    float* foc = column + rows + 2;
    const double span = std::max(1e-9, x_right - x_left);
    // Without antialiasing (the preview) every other column is computed and shown twice:
    // a line moves less than a row between two columns unless it is steep.
    const int step = antialiased ? 1 : 2;
    for (int c = c0; c < c1; c += step) {
        std::fill(column, column + 2 * (rows + 2), 0.0f);
        const float t = static_cast<float>((c + 0.5 * step - x_left) / span);
        for (const Line& l : lines.context) add_span(ctx, rows, t, l, antialiased);
        for (const Line& l : lines.focus) add_span(foc, rows, t, l, antialiased);
        float sc = 0.0f, sf = 0.0f;
        std::uint8_t* px = block + static_cast<std::size_t>(c - block_x0) * 4;
        const std::size_t row_bytes = static_cast<std::size_t>(block_width) * 4;
        const bool twice = step == 2 && c + 1 < c1;
        for (int r = 0; r < rows; ++r, px += row_bytes) {
            sc += ctx[r];
            sf += foc[r];
            shade.shade(sc, sf, px);
            if (twice) std::memcpy(px + 4, px, 4);
        }
    }
}

void histogram(std::span<const std::uint16_t> rows_of_items, std::span<const float> doi,
               std::size_t stride, float weight, int rows, int bins, Histogram& out) {
    out.total.assign(static_cast<std::size_t>(bins), 0.0f);
    out.focus.assign(static_cast<std::size_t>(bins), 0.0f);
    for (std::size_t k = 0; k < rows_of_items.size(); ++k) {
        const std::uint16_t r = rows_of_items[k];
        if (r == kNoRow) continue;
        // Row 0 is the top: the bottom bin first.
        const int bin = bins - 1 - static_cast<int>(static_cast<long>(r) * bins / rows);
        out.total[static_cast<std::size_t>(bin)] += weight;
        if (!doi.empty()) out.focus[static_cast<std::size_t>(bin)] += doi[k * stride] * weight;
    }
}

}  // namespace fovea::instruments::explore::detail
