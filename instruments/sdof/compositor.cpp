#include "instruments/sdof/compositor.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "instruments/sdof/detail/box_kernels.h"
#include "instruments/sdof/detail/composite_plan.h"
#include "instruments/sdof/detail/pixel_ops.h"
#include "models/parallel.h"

namespace fovea::instruments::sdof {

namespace detail {

// Each phase is a parallel loop over units of a fixed size, so which thread does what
// never changes a pixel.
inline constexpr int kBandRows = kStripPixels;             // rows pass: one transposed band
inline constexpr int kFrameBandRows = 16;                  // drawing
inline constexpr std::int64_t kWholeBufferPixels = 65536;  // filtered by one unit
inline constexpr int kWhole = -1;                          // Unit::start of such a unit

class CompositorImpl {
  public:
    explicit CompositorImpl(const CompositorConfig& c)
        : config(sanitised(c)), scratch(static_cast<std::size_t>(config.threads)) {}

    CompositeStats composite(std::span<const Layer> layers, RgbaView frame);

    const CompositorConfig config;

  private:
    struct Unit {
        std::uint32_t buffer;
        int start;  // first row (rows pass) or column (columns pass), buffer resolution
    };
    struct WorkerScratch {
        LineScratch lines;
        std::vector<std::uint8_t> rows;  // full-resolution rows being filled or upsampled
    };

    static CompositorConfig sanitised(CompositorConfig c) {
        c.threads = std::max(1, c.threads);
        c.passes = std::clamp(c.passes, 1, 3);
        c.reduce_above = std::max(0.0f, c.reduce_above);
        return c;
    }

    std::uint8_t* pixels(const BlurBuffer& b) { return arena.data() + b.offset; }
    void fill_row(const BlurBuffer& b, int y, std::uint8_t* out) const;
    void rows_pass(const Unit& u, WorkerScratch& s);
    void columns_pass(const Unit& u, WorkerScratch& s);
    void draw_band(int band, WorkerScratch& s);

    std::vector<WorkerScratch> scratch;  // one per worker of a loop
    Plan plan;
    std::vector<std::uint8_t> arena;
    std::vector<Unit> row_units, column_units;
    std::span<const Layer> layers;
    RgbaView frame;
};

// Row y (full resolution, buffer coordinates) of buffer b's members drawn over
// transparency. Over transparency "over" is a copy, so while members do not overlap
// (tiles of a grid) their spans are copied and only the gaps cleared.
void CompositorImpl::fill_row(const BlurBuffer& b, int y, std::uint8_t* out) const {
    const int width = b.area.x1 - b.area.x0;
    const int fy = b.area.y0 + y;
    int covered = 0;  // [0, covered) is written; members so far were left to right
    bool disjoint = true;
    for (std::uint32_t m = 0; m < b.member_count; ++m) {
        const Layer& l = layers[plan.members[b.first_member + m]];
        if (fy < l.y || fy >= l.y + l.pixels.height) continue;
        const int x0 = std::max(l.x, b.area.x0) - b.area.x0;
        const int x1 = std::min(l.x + l.pixels.width, b.area.x1) - b.area.x0;
        if (x1 <= x0) continue;
        const std::uint8_t* src = l.pixels.at(x0 + b.area.x0 - l.x, fy - l.y);
        if (disjoint && x0 >= covered) {
            std::memset(out + 4 * covered, 0, static_cast<std::size_t>(x0 - covered) * 4);
            std::memcpy(out + 4 * x0, src, static_cast<std::size_t>(x1 - x0) * 4);
            covered = x1;
            continue;
        }
        if (disjoint) {  // an overlap or a member to the left: from here on, blend
            std::memset(out + 4 * covered, 0, static_cast<std::size_t>(width - covered) * 4);
            covered = width;
            disjoint = false;
        }
        over_row(out + 4 * x0, src, x1 - x0);
    }
    if (covered < width)
        std::memset(out + 4 * covered, 0, static_cast<std::size_t>(width - covered) * 4);
}

void CompositorImpl::rows_pass(const Unit& u, WorkerScratch& s) {
    const BlurBuffer& b = plan.buffers[u.buffer];
    const int rows = std::min(kBandRows, b.height - u.start);
    std::uint8_t* top = pixels(b) + u.start * b.stride();
    const int full_width = b.area.x1 - b.area.x0, full_height = b.area.y1 - b.area.y0;
    if (b.factor == 1) {
        for (int r = 0; r < rows; ++r) fill_row(b, u.start + r, top + r * b.stride());
    } else {
        const std::ptrdiff_t full_stride = std::ptrdiff_t{4} * full_width;
        s.rows.resize(static_cast<std::size_t>(full_stride) * b.factor);
        for (int r = 0; r < rows; ++r) {
            const int y0 = (u.start + r) * b.factor;
            for (int dy = 0; dy < b.factor; ++dy) {
                std::uint8_t* row = s.rows.data() + dy * full_stride;
                if (y0 + dy < full_height)
                    fill_row(b, y0 + dy, row);
                else
                    std::memset(row, 0, static_cast<std::size_t>(full_stride));
            }
            downsample_row(s.rows.data(), full_stride, full_width, b.factor, top + r * b.stride());
        }
    }
    // Rows no member reaches (the margins above and below) are transparent: nothing
    // to filter along them.
    const int fy0 = b.area.y0 + u.start * b.factor,
              fy1 = std::min(b.area.y1, fy0 + rows * b.factor);
    for (std::uint32_t m = 0; m < b.member_count; ++m) {
        const Layer& l = layers[plan.members[b.first_member + m]];
        if (l.y < fy1 && l.y + l.pixels.height > fy0) {
            s.lines.blur_band(top, b.stride(), rows, b.width, b.kernel, config.passes);
            return;
        }
    }
}

void CompositorImpl::columns_pass(const Unit& u, WorkerScratch& s) {
    const BlurBuffer& b = plan.buffers[u.buffer];
    const int width = std::min(kStripPixels, b.width - u.start);
    std::uint8_t* top = pixels(b) + 4 * u.start;
    s.lines.blur_strip(top, b.stride(), b.height, width, b.kernel, config.passes);
    if (b.factor == 1) return;
    // Vertical half of the bilinear upsampling, for this strip.
    std::uint8_t* up = arena.data() + b.upsampled_offset + 4 * u.start;
    const int full_height = b.area.y1 - b.area.y0;
    UpsampleTap taps[8];
    for (int p = 0; p < b.factor; ++p) taps[p] = upsample_tap(p, b.factor);
    for (int y = 0; y < full_height; ++y) {
        const UpsampleTap t = taps[y % b.factor];
        const int v = y / b.factor + t.offset;
        const int va = std::clamp(v, 0, b.height - 1), vb = std::clamp(v + 1, 0, b.height - 1);
        lerp_row(top + va * b.stride(), top + vb * b.stride(), t.weight, 4 * width,
                 up + y * b.stride());
    }
}

void CompositorImpl::draw_band(int band, WorkerScratch& s) {
    const int y_begin = band * kFrameBandRows,
              y_end = std::min(frame.height, y_begin + kFrameBandRows);
    for (const DrawItem& item : plan.order) {
        if (item.buffer) {
            const BlurBuffer& b = plan.buffers[item.index];
            const int x0 = std::max(0, b.area.x0), x1 = std::min(frame.width, b.area.x1);
            const int y0 = std::max(y_begin, b.area.y0), y1 = std::min(y_end, b.area.y1);
            if (x1 <= x0 || y1 <= y0) continue;
            const std::uint8_t* base =
                b.factor == 1 ? pixels(b) : arena.data() + b.upsampled_offset;
            if (b.factor > 1) s.rows.resize(static_cast<std::size_t>(x1 - x0) * 4);
            for (int y = y0; y < y1; ++y) {
                const std::uint8_t* row = base + (y - b.area.y0) * b.stride();
                if (b.factor == 1) {
                    over_row(frame.at(x0, y), row + 4 * (x0 - b.area.x0), x1 - x0);
                } else {
                    upsample_row(row, b.width, b.factor, x0 - b.area.x0, x1 - x0, s.rows.data());
                    over_row(frame.at(x0, y), s.rows.data(), x1 - x0);
                }
            }
        } else {
            const Layer& l = layers[item.index];
            const int x0 = std::max(0, l.x), x1 = std::min(frame.width, l.x + l.pixels.width);
            const int y0 = std::max(y_begin, l.y), y1 = std::min(y_end, l.y + l.pixels.height);
            for (int y = y0; y < y1 && x1 > x0; ++y)
                over_row(frame.at(x0, y), l.pixels.at(x0 - l.x, y - l.y), x1 - x0);
        }
    }
}

CompositeStats CompositorImpl::composite(std::span<const Layer> all, RgbaView target) {
    layers = all;
    frame = target;
    make_plan(layers, frame.width, frame.height, config, plan);
    if (arena.size() < plan.arena_bytes) arena.resize(plan.arena_bytes);

    // A small buffer (a tile) is filtered whole by one unit, rows then columns, while it
    // is in cache; a large one (a merged plane, a board layer) is split into row bands
    // and, after a barrier, column strips. Fewer barriers also matter on a busy machine,
    // where each one can wait for a descheduled thread.
    row_units.clear();
    column_units.clear();
    for (std::uint32_t i = 0; i < plan.buffers.size(); ++i) {
        const BlurBuffer& b = plan.buffers[i];
        if (std::int64_t{b.width} * b.height <= kWholeBufferPixels) {
            row_units.push_back({i, kWhole});
            continue;
        }
        for (int y = 0; y < b.height; y += kBandRows) row_units.push_back({i, y});
        for (int x = 0; x < b.width; x += kStripPixels) column_units.push_back({i, x});
    }
    const int threads = config.threads;
    models::parallel_for(row_units.size(), threads, [&](std::size_t u, int w) {
        const Unit& unit = row_units[u];
        if (unit.start != kWhole) return rows_pass(unit, scratch[w]);
        const BlurBuffer& b = plan.buffers[unit.buffer];
        for (int y = 0; y < b.height; y += kBandRows) rows_pass({unit.buffer, y}, scratch[w]);
        for (int x = 0; x < b.width; x += kStripPixels) columns_pass({unit.buffer, x}, scratch[w]);
    });
    models::parallel_for(column_units.size(), threads,
                         [&](std::size_t u, int w) { columns_pass(column_units[u], scratch[w]); });
    const int bands = (frame.height + kFrameBandRows - 1) / kFrameBandRows;
    models::parallel_for(static_cast<std::size_t>(bands), threads,
                         [&](std::size_t u, int w) { draw_band(static_cast<int>(u), scratch[w]); });
    layers = {};
    return plan.stats;
}

}  // namespace detail

Compositor::Compositor(const CompositorConfig& config)
    : impl_(std::make_unique<detail::CompositorImpl>(config)) {}
Compositor::~Compositor() = default;

CompositeStats Compositor::composite(std::span<const Layer> layers, RgbaView frame) {
    return impl_->composite(layers, frame);
}

const CompositorConfig& Compositor::config() const {
    return impl_->config;
}

}  // namespace fovea::instruments::sdof
