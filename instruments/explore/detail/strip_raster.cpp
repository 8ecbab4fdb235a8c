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

void bin_strip(std::span<const std::uint16_t> left, std::span<const std::uint16_t> right,
               std::span<const float> doi, std::size_t stride, float weight, int rows,
               double row_scale, double width_px, BinScratch& scratch, StripLines& out) {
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
    out.context.clear();
    out.focus.clear();
    const float inv_width = static_cast<float>(1.0 / std::max(1.0, width_px));
    const float scale = static_cast<float>(row_scale);
    // A band `scale` rows high (a 1-pixel line at scale 1) covers scale + |slope| rows of a
    // column with the ink of a line of that slope spread evenly over them.
    auto line = [inv_width, scale](int a, int b, float w) {
        const float dy = static_cast<float>(b - a) * scale;
        const float slope = std::abs(dy) * inv_width;  // pixel rows per column
        const float h = scale + slope;
        return Line{(static_cast<float>(a) + 0.5f) * scale, dy, 0.5f * h,
                    w * std::sqrt(1.0f + slope * slope) / h};
    };
    for (int a = 0; a < rows; ++a) {
        float* c = ctx + static_cast<std::size_t>(a) * rows;
        float* f = foc + static_cast<std::size_t>(a) * rows;
        for (int b = 0; b < rows; ++b) {
            // Context weights of focus-only bins are rounding residue: not a line.
            if (c[b] > 1e-4f * weight) out.context.push_back(line(a, b, c[b]));
            if (f[b] > 0.0f) out.focus.push_back(line(a, b, f[b]));
            c[b] = f[b] = 0.0f;
        }
    }
}

namespace {

// Adds one line's coverage in a column to the step buffer `steps` (rows + 2 entries;
// its prefix sum is the coverage per row). Antialiased: the covered span [lo, hi] with
// fractional ends; otherwise the whole rows whose centres it covers.
inline void add_span(float* steps, int rows, float y, const Line& l, bool antialiased) {
    float lo = y - l.half, hi = y + l.half;
    if (hi <= 0.0f || lo >= static_cast<float>(rows)) return;
    if (antialiased) {
        lo = std::max(lo, 0.0f);
        hi = std::min(hi, static_cast<float>(rows));
        const int k0 = static_cast<int>(lo), k1 = static_cast<int>(hi);
        const float f0 = lo - static_cast<float>(k0), f1 = hi - static_cast<float>(k1);
        steps[k0] += l.cover * (1.0f - f0);
        steps[k0 + 1] += l.cover * f0;
        steps[k1] -= l.cover * (1.0f - f1);
        steps[k1 + 1] -= l.cover * f1;
        return;
    }
    int k0 = static_cast<int>(std::floor(lo + 0.5f)), k1 = static_cast<int>(std::floor(hi - 0.5f));
    k0 = std::clamp(k0, 0, rows - 1);
    k1 = std::clamp(std::max(k1, k0), 0, rows - 1);
    // The same ink over whole rows.
    const float per_row = l.cover * (hi - lo) / static_cast<float>(k1 - k0 + 1);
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
        for (const Line& l : lines.context) add_span(ctx, rows, l.y0 + l.dy * t, l, antialiased);
        for (const Line& l : lines.focus) add_span(foc, rows, l.y0 + l.dy * t, l, antialiased);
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
