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

void coarse_rows(std::span<const std::uint16_t> pixel_rows, int rows, int coarse,
                 std::vector<std::uint16_t>& out) {
    out.resize(pixel_rows.size());
    for (std::size_t i = 0; i < pixel_rows.size(); ++i) {
        const std::uint16_t r = pixel_rows[i];
        out[i] =
            r == kNoRow ? kNoRow : static_cast<std::uint16_t>(static_cast<int>(r) * coarse / rows);
    }
}

void LineSet::clear() {
    y0_.clear(), dy_.clear(), half_.clear(), dhalf_.clear(), ink_.clear();
}

void LineSet::push_back(const Line& l) {
    y0_.push_back(l.y0), dy_.push_back(l.dy), half_.push_back(l.half);
    dhalf_.push_back(l.dhalf), ink_.push_back(l.ink);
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
// rows) as lines, or as one band when the cell holds at least bands.min_lines of them;
// zeroes the cell.
void list_cell(float* w, int rows, float min_w, int a0, int a1, int b0, int b1, const Bands& bands,
               float scale, float inv_width, LineSet& out) {
    {
        // Rows relative to the cell's corner (0 to 7), so that float sums of their squares
        // keep the variance's digits; summed without branches (a vector loop per row).
        int count = 0;
        float sum = 0, sa = 0, sb = 0, saa = 0, sbb = 0;
        for (int a = a0; a < a1; ++a) {
            const float* row = w + static_cast<std::size_t>(a) * rows;
            const float fa = static_cast<float>(a - a0);
            float row_sum = 0, row_sb = 0, row_sbb = 0;
            for (int b = b0; b < b1; ++b) {
                const float x = row[b] > min_w ? row[b] : 0.0f;
                const float fb = static_cast<float>(b - b0);
                count += row[b] > min_w ? 1 : 0;
                row_sum += x, row_sb += x * fb, row_sbb += x * fb * fb;
            }
            sum += row_sum, sa += row_sum * fa, saa += row_sum * fa * fa;
            sb += row_sb, sbb += row_sbb;
        }
        if (count >= bands.min_lines) {
            // Centred on the weighted mean rows, as high at each axis as the rows there
            // spread: n rows evenly filled have variance (n^2 - 1) / 12.
            const float ma = sa / sum, mb = sb / sum;
            const float va = std::max(0.0f, saa / sum - ma * ma),
                        vb = std::max(0.0f, sbb / sum - mb * mb);
            out.push_back(band((static_cast<float>(a0) + ma + 0.5f) * scale,
                               (static_cast<float>(b0) + mb + 0.5f) * scale,
                               std::sqrt(12.0f * va + 1.0f) * scale,
                               std::sqrt(12.0f * vb + 1.0f) * scale, sum, inv_width));
            for (int a = a0; a < a1; ++a)
                std::fill_n(w + static_cast<std::size_t>(a) * rows + b0, b1 - b0, 0.0f);
            return;
        }
        // Weights are never negative: with min_w 0 an empty cell is all zeros already.
        if (count == 0 && !(min_w > 0.0f)) return;
    }
    for (int a = a0; a < a1; ++a)
        for (int b = b0; b < b1; ++b) {
            float& x = w[static_cast<std::size_t>(a) * rows + b];
            if (x > min_w)
                out.push_back(band((static_cast<float>(a) + 0.5f) * scale,
                                   (static_cast<float>(b) + 0.5f) * scale, scale, scale, x,
                                   inv_width));
            x = 0.0f;
        }
}

// Lists the bins of one buffer (rows x rows), `non_empty` of them above min_w, as lines
// and zeroes it, in one pass over it where every bin is a line (a separate clearing pass
// cost as much as the listing).
void list_lines(float* w, int rows, float min_w, std::size_t non_empty, const Bands& bands,
                float scale, float inv_width, LineSet& out) {
    out.clear();
    // Bands only where exact lines would cost more than the budget.
    const bool banded = bands.cell_rows > 1 && non_empty > bands.exact_up_to;
    if (!banded) {
        for (int a = 0; a < rows; ++a)
            for (int b = 0; b < rows; ++b) {
                float& x = w[static_cast<std::size_t>(a) * rows + b];
                if (x > min_w)
                    out.push_back(band((static_cast<float>(a) + 0.5f) * scale,
                                       (static_cast<float>(b) + 0.5f) * scale, scale, scale, x,
                                       inv_width));
                x = 0.0f;
            }
        return;
    }
    const int cell = bands.cell_rows;
    for (int a0 = 0; a0 < rows; a0 += cell)
        for (int b0 = 0; b0 < rows; b0 += cell)
            list_cell(w, rows, min_w, a0, std::min(rows, a0 + cell), b0, std::min(rows, b0 + cell),
                      bands, scale, inv_width, out);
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
    // Bins above their listing threshold are counted as they cross it (weights only add,
    // so each crosses once): the banding decision then needs no pass over the buffers.
    const float ctx_min = 1e-4f * weight;  // context weights of focus-only bins: residue
    std::size_t ctx_count = 0, foc_count = 0;
    if (doi.empty()) {
        for (std::size_t k = 0; k < n; ++k)
            if (left[k] != kNoRow && right[k] != kNoRow) {
                float& c = ctx[static_cast<std::size_t>(left[k]) * rows + right[k]];
                ctx_count += c <= ctx_min ? 1 : 0;  // weight > ctx_min: this one crosses
                c += weight;
            }
    } else {
        for (std::size_t k = 0; k < n; ++k) {
            if (left[k] == kNoRow || right[k] == kNoRow) continue;
            const std::size_t cell = static_cast<std::size_t>(left[k]) * rows + right[k];
            const float d = doi[k * stride] * weight;
            const float c0 = ctx[cell], f0 = foc[cell];
            ctx[cell] = c0 + (weight - d);
            foc[cell] = f0 + d;
            ctx_count += (c0 <= ctx_min) & (ctx[cell] > ctx_min) ? 1 : 0;
            foc_count += (f0 <= 0.0f) & (foc[cell] > 0.0f) ? 1 : 0;
        }
    }
    const float inv_width = static_cast<float>(1.0 / std::max(1.0, width_px));
    const float scale = static_cast<float>(row_scale);
    list_lines(ctx, rows, ctx_min, ctx_count, bands, scale, inv_width, out.context);
    list_lines(foc, rows, 0.0f, foc_count, bands, scale, inv_width, out.focus);
}

namespace {

// A column's spans are computed for kChunk lines at a time into this, then added to the
// column's step buffer (rows + 2 entries; its prefix sum is the coverage per row): the
// first loop has no stores to the buffer and so runs as vector code.
constexpr std::size_t kChunk = 256;
// The preview computes one column in this many (draw_columns()): 4 took 35 % less CPU
// per preview frame than 2 in explore_bench, 3 took 17 % less.
constexpr int kPreviewColumnStep = 4;
struct Spans {
    int lo[kChunk], hi[kChunk];                                          // rows of the steps
    float up[kChunk], up_next[kChunk], down[kChunk], down_next[kChunk];  // their sizes
};

// Antialiased: the covered span [lo, hi] with fractional ends, added as two steps up at
// row lo (split between it and the next row by lo's fraction) and two down at hi. A
// line outside the column's rows adds steps of 0 (clamped rows keep them in the buffer).
void antialiased_spans(const LineSet& set, std::size_t begin, std::size_t n, float t, int rows,
                       Spans& s) {
    const float* __restrict y0 = set.y0() + begin;
    const float* __restrict dy = set.dy() + begin;
    const float* __restrict half0 = set.half() + begin;
    const float* __restrict dhalf = set.dhalf() + begin;
    const float* __restrict ink = set.ink() + begin;
    const float end = static_cast<float>(rows);
    for (std::size_t i = 0; i < n; ++i) {
        const float y = y0[i] + dy[i] * t, half = half0[i] + dhalf[i] * t;
        const float cover = ink[i] / (2.0f * half);
        const float lo = std::min(std::max(y - half, 0.0f), end);
        const float hi = std::min(std::max(y + half, 0.0f), end);
        const bool inside = (y + half > 0.0f) & (y - half < end);
        const int k0 = static_cast<int>(lo), k1 = static_cast<int>(hi);
        const float f0 = lo - static_cast<float>(k0), f1 = hi - static_cast<float>(k1);
        const float c = inside ? cover : 0.0f;
        s.lo[i] = k0, s.hi[i] = k1;
        s.up[i] = c * (1.0f - f0), s.up_next[i] = c * f0;
        s.down[i] = c * (1.0f - f1), s.down_next[i] = c * f1;
    }
}

// floor for the rows a line can reach (well inside int), without SSE4.1's round.
inline int floor_int(float x) {
    const int i = static_cast<int>(x);
    return i - (static_cast<float>(i) > x ? 1 : 0);
}

// Without antialiasing: the same ink over the whole rows whose centres the span covers
// (at least one row), as one step up and one down. The span is widened by `widen` rows
// per row of the line's rise across the strip: a column shown for several covers the
// rows the line crosses in all of them, so a steep line stays unbroken.
void whole_row_spans(const LineSet& set, std::size_t begin, std::size_t n, float t, int rows,
                     float widen, Spans& s) {
    const float* __restrict y0 = set.y0() + begin;
    const float* __restrict dy = set.dy() + begin;
    const float* __restrict half0 = set.half() + begin;
    const float* __restrict dhalf = set.dhalf() + begin;
    const float* __restrict ink = set.ink() + begin;
    const float end = static_cast<float>(rows);
    for (std::size_t i = 0; i < n; ++i) {
        const float y = y0[i] + dy[i] * t;
        const float half = half0[i] + dhalf[i] * t + std::abs(dy[i]) * widen;
        const float cover = ink[i] / (2.0f * half);
        const float lo = y - half, hi = y + half;
        const bool inside = (hi > 0.0f) & (lo < end);
        // Clamped before the conversion so that a far line's rows stay in int range.
        const int k0 = std::clamp(floor_int(std::clamp(lo, -1.0f, end) + 0.5f), 0, rows - 1);
        const int k1 = std::clamp(std::max(floor_int(std::clamp(hi, -1.0f, end + 1.0f) - 0.5f), k0),
                                  0, rows - 1);
        const float per_row = cover * (hi - lo) / static_cast<float>(k1 - k0 + 1);
        s.lo[i] = k0, s.hi[i] = k1 + 1;
        s.up[i] = inside ? per_row : 0.0f;
    }
}

// One column's coverage of every line of `set` into `steps`, in the lines' order
// (`widen`: whole_row_spans()).
void add_spans(const LineSet& set, float t, int rows, bool antialiased, float widen, Spans& s,
               float* steps) {
    for (std::size_t begin = 0; begin < set.size(); begin += kChunk) {
        const std::size_t n = std::min(kChunk, set.size() - begin);
        if (antialiased) {
            antialiased_spans(set, begin, n, t, rows, s);
            for (std::size_t i = 0; i < n; ++i) {
                steps[s.lo[i]] += s.up[i];
                steps[s.lo[i] + 1] += s.up_next[i];
                steps[s.hi[i]] -= s.down[i];
                steps[s.hi[i] + 1] -= s.down_next[i];
            }
        } else {
            whole_row_spans(set, begin, n, t, rows, widen, s);
            for (std::size_t i = 0; i < n; ++i) {
                steps[s.lo[i]] += s.up[i];
                steps[s.hi[i]] -= s.up[i];
            }
        }
    }
}

}  // namespace

void draw_columns(const StripLines& lines, int rows, double x_left, double x_right, int c0, int c1,
                  bool antialiased, const DensityShade& shade, float* column, std::uint8_t* block,
                  int block_x0, int block_width) {
    float* ctx = column;
    float* foc = column + rows + 2;
    const double span = std::max(1e-9, x_right - x_left);
    Spans spans;
    // Without antialiasing (the preview) one column in kPreviewColumnStep is computed, at
    // the middle of its run, and shown for the whole run; its spans cover the rows the
    // line crosses over the run (so a line's ink per column is the same, spread over its
    // rise there: a box filter across the run, and a steep line stays unbroken). The span
    // work is the preview's largest part (issue #22 item 8).
    const int step = antialiased ? 1 : kPreviewColumnStep;
    const float widen = static_cast<float>(0.5 * (step - 1) / span);
    for (int c = c0; c < c1; c += step) {
        std::fill(column, column + 2 * (rows + 2), 0.0f);
        const float t = static_cast<float>((c + 0.5 * step - x_left) / span);
        add_spans(lines.context, t, rows, antialiased, widen, spans, ctx);
        add_spans(lines.focus, t, rows, antialiased, widen, spans, foc);
        float sc = 0.0f, sf = 0.0f;
        std::uint8_t* px = block + static_cast<std::size_t>(c - block_x0) * 4;
        const std::size_t row_bytes = static_cast<std::size_t>(block_width) * 4;
        const int copies = std::min(step, c1 - c) - 1;  // the run's other columns
        for (int r = 0; r < rows; ++r, px += row_bytes) {
            sc += ctx[r];
            sf += foc[r];
            shade.shade(sc, sf, px);
            for (int k = 1; k <= copies; ++k) std::memcpy(px + 4 * k, px, 4);
        }
    }
}

void histogram(std::span<const std::uint16_t> rows_of_items, std::span<const float> doi,
               std::size_t stride, float weight, int rows, int bins, Histogram& out) {
    out.total.assign(static_cast<std::size_t>(bins), 0.0f);
    out.focus.assign(static_cast<std::size_t>(bins), 0.0f);
    // The bin of each row, looked up (a division per item cost more than the counting).
    // Row 0 is the top: the bottom bin first.
    std::vector<int> bin_of(static_cast<std::size_t>(rows));
    for (int r = 0; r < rows; ++r)
        bin_of[static_cast<std::size_t>(r)] =
            bins - 1 - static_cast<int>(static_cast<long>(r) * bins / rows);
    for (std::size_t k = 0; k < rows_of_items.size(); ++k) {
        const std::uint16_t r = rows_of_items[k];
        if (r == kNoRow) continue;
        const int bin = bin_of[r];
        out.total[static_cast<std::size_t>(bin)] += weight;
        if (!doi.empty()) out.focus[static_cast<std::size_t>(bin)] += doi[k * stride] * weight;
    }
}

}  // namespace fovea::instruments::explore::detail
