#include "instruments/explore/plot_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#include "instruments/explore/density.h"
#include "instruments/explore/detail/strip_raster.h"
#include "models/parallel.h"

namespace fovea::instruments::explore {

namespace {

constexpr int kColumnsPerUnit = 16;  // columns of one strip drawn by one pool unit
// The preview bins items by rows this many pixels high: a strip's bins, and so the lines
// drawn in each of its columns, are then at most (rows / 8)^2 whatever the item count.
constexpr int kPreviewRowsPerBin = 8;
// At full quality a strip buffer of more than 2^14 lines groups its bins in cells 8 rows
// high, and a cell of at least 8 lines is drawn as one band (plot_renderer.h): then a
// strip draws at most 2^14 lines per buffer or, per cell, one band or 7 lines.
constexpr detail::Bands kFullBands{.cell_rows = 8, .min_lines = 8, .exact_up_to = 1u << 14};
constexpr double kMinReference = 32.0;  // lines: the least density drawn at full tone

// What a strip's pixels depend on: when all of it is the same, the cached pixels are.
struct StripKey {
    std::uint64_t table_version = 0, doi_version = 0;
    std::size_t left_column = 0, right_column = 0;
    AxisMap left_map, right_map;
    double x_left = 0, x_right = 0;
    int top = 0, rows = 0;
    std::size_t stride = 1;
    Quality quality = Quality::Full;
    float context_ref = 0, focus_ref = 0;
    PlotStyle style;
    bool operator==(const StripKey&) const = default;
};

struct CachedStrip {
    std::optional<StripKey> key;
    int x0 = 0, width = 0;
    std::vector<std::uint8_t> rgba;  // width x rows
};

void fill_background(Image& out, Rgb bg) {
    for (std::size_t i = 0; i < out.rgba.size(); i += 4)
        out.rgba[i] = bg.r, out.rgba[i + 1] = bg.g, out.rgba[i + 2] = bg.b, out.rgba[i + 3] = 255;
}

void blend(std::uint8_t* px, Rgb c, float a) {
    px[0] = static_cast<std::uint8_t>(px[0] + (c.r - px[0]) * a + 0.5f);
    px[1] = static_cast<std::uint8_t>(px[1] + (c.g - px[1]) * a + 0.5f);
    px[2] = static_cast<std::uint8_t>(px[2] + (c.b - px[2]) * a + 0.5f);
}

// Bars to the right of the axis, as wide as their share of the fullest bin allows
// (thesis 5.3.1): all items in the axis colour, the focus over them in the focus colour.
void draw_histogram(const detail::Histogram& h, const PlotGeometry& g, std::size_t axis,
                    const PlotStyle& style, Image& out) {
    const int bins = static_cast<int>(h.total.size());
    if (bins == 0) return;
    const float fullest = *std::max_element(h.total.begin(), h.total.end());
    if (!(fullest > 0.0f)) return;
    double room = g.width * 0.05;
    if (g.strips() > 0) room = 0.35 * (g.axis_x[1] - g.axis_x[0]);
    const int x0 = static_cast<int>(std::lround(g.axis_x[axis])) + 2;
    room = std::min(room, static_cast<double>(g.width - 4 - x0));  // the last axis' margin
    for (int b = 0; b < bins; ++b) {
        const int y_top = g.top + (bins - 1 - b) * g.rows / bins;
        const int y_end = g.top + (bins - b) * g.rows / bins - 1;  // a gap row between bars
        const int total_px = static_cast<int>(std::lround(room * h.total[b] / fullest));
        const int focus_px = static_cast<int>(std::lround(room * h.focus[b] / fullest));
        for (int y = y_top; y < y_end; ++y)
            for (int x = x0; x < std::min(out.width, x0 + total_px); ++x)
                blend(out.at(x, y), x - x0 < focus_px ? style.focus_sparse : style.axis,
                      style.histogram_opacity);
    }
}

void draw_axis_lines(const PlotGeometry& g, const PlotStyle& style, Image& out) {
    for (double x : g.axis_x) {
        const int c = static_cast<int>(std::lround(x));
        if (c < 0 || c >= out.width) continue;
        for (int y = g.top; y < g.top + g.rows && y < out.height; ++y) {
            std::uint8_t* px = out.at(c, y);
            px[0] = style.axis.r, px[1] = style.axis.g, px[2] = style.axis.b;
        }
    }
}

}  // namespace

struct PlotRenderer::State {
    std::vector<CachedStrip> strips;
    std::vector<std::vector<std::uint16_t>> axis_rows;   // item bin rows per axis, this render
    std::vector<std::vector<std::uint16_t>> pixel_rows;  // the preview's rows in pixels
    std::vector<detail::BinScratch> bins;                // per worker
    std::vector<std::vector<float>> columns;             // per worker
    std::vector<detail::StripLines> lines;               // per strip of this render
};

PlotRenderer::PlotRenderer() : state_(std::make_unique<State>()) {}
PlotRenderer::~PlotRenderer() = default;

void PlotRenderer::clear_cache() {
    // The pixels are forgotten, their memory kept for the next render.
    for (CachedStrip& c : state_->strips) c.key.reset();
}

void PlotRenderer::render(const PlotRequest& r, Image& out) {
    State& s = *state_;
    stats_ = {};
    out.width = r.width;
    out.height = r.height;
    out.rgba.assign(static_cast<std::size_t>(r.width) * r.height * 4, 0);
    fill_background(out, r.style.background);
    if (!r.table || r.axes.empty()) return;
    const ItemTable& table = *r.table;
    const PlotGeometry g = plot_geometry(r.width, r.height, r.axes.size(), r.margins);
    const std::vector<AxisMap> maps = axis_maps(table, r.axes, r.mapping);
    const std::span<const float> doi =
        r.doi.size() == table.size() ? r.doi : std::span<const float>{};
    const int rows = std::min(g.rows, static_cast<int>(detail::kNoRow));
    const std::size_t n = table.size();
    const bool preview = r.quality == Quality::Preview;
    const int bin_rows = preview ? std::max(1, rows / kPreviewRowsPerBin) : rows;
    const double row_scale = static_cast<double>(rows) / bin_rows;

    // The preview draws every stride-th item with the weight of the items it stands for.
    std::size_t stride = 1;
    if (preview && r.preview_items > 0 && n > r.preview_items)
        stride = (n + r.preview_items - 1) / r.preview_items;
    const float weight = static_cast<float>(stride);
    // Tone references: a pixel crossed by four times the average line count per row is
    // full, and never fewer than kMinReference lines, so that a few items still show
    // their overdraw (one line alone is faint).
    double focus_sum = 0.0;
    for (float d : doi) focus_sum += d;
    const auto reference = [rows](double lines) {
        return static_cast<float>(std::max(kMinReference, 4.0 * lines / rows));
    };
    const float context_ref = reference(static_cast<double>(n) - focus_sum);
    const float focus_ref = reference(focus_sum);
    const DensityShade shade(r.style, context_ref, focus_ref);

    // Which strips must be drawn again.
    const std::size_t strip_count = g.strips();
    s.strips.resize(strip_count);
    s.axis_rows.resize(r.axes.size());
    s.pixel_rows.resize(r.axes.size());
    std::vector<std::size_t> redraw;
    for (std::size_t k = 0; k < strip_count; ++k) {
        const StripKey key{r.table_version, r.doi_version, r.axes[k].column, r.axes[k + 1].column,
                           maps[k],         maps[k + 1],   g.axis_x[k],      g.axis_x[k + 1],
                           g.top,           rows,          stride,           r.quality,
                           context_ref,     focus_ref,     r.style};
        CachedStrip& c = s.strips[k];
        if (c.key == key) {
            ++stats_.strips_reused;
            continue;
        }
        c.key = key;
        c.x0 = g.strip_begin(k);
        c.width = std::max(0, g.strip_end(k) - c.x0);
        c.rgba.assign(static_cast<std::size_t>(c.width) * rows * 4, 0);
        redraw.push_back(k);
    }
    stats_.strips_drawn = redraw.size();

    // Rows of the axes that need them: beside a redrawn strip, or for a histogram.
    std::vector<char> wanted(r.axes.size(), r.histogram_bins > 0 ? 1 : 0);
    for (std::size_t k : redraw) wanted[k] = wanted[k + 1] = 1;
    models::parallel_for(r.axes.size(), r.threads, [&](std::size_t a, int) {
        if (!wanted[a]) return;
        const std::span<const double> values = table.column(r.axes[a].column);
        if (bin_rows == rows) {
            detail::item_rows(values, maps[a], rows, stride, s.axis_rows[a]);
            return;
        }
        // The preview's items are read once (at their stride every one is a cache line of
        // its own): their pixel rows for the histograms, and the bins from those.
        detail::item_rows(values, maps[a], rows, stride, s.pixel_rows[a]);
        detail::coarse_rows(s.pixel_rows[a], rows, bin_rows, s.axis_rows[a]);
    });

    // Bin each strip's segments (a strip per unit), then draw their column blocks.
    const int workers = std::max(1, r.threads);
    s.bins.resize(static_cast<std::size_t>(workers));
    s.columns.resize(static_cast<std::size_t>(workers));
    s.lines.resize(strip_count);
    models::parallel_for(redraw.size(), workers, [&](std::size_t u, int worker) {
        const std::size_t k = redraw[u];
        detail::bin_strip(s.axis_rows[k], s.axis_rows[k + 1], doi, stride, weight, bin_rows,
                          row_scale, g.axis_x[k + 1] - g.axis_x[k],
                          preview ? detail::Bands{} : kFullBands,
                          s.bins[static_cast<std::size_t>(worker)], s.lines[k]);
    });
    struct Unit {
        std::size_t strip;
        int c0, c1;
    };
    std::vector<Unit> units;
    for (std::size_t k : redraw) {
        const CachedStrip& c = s.strips[k];
        stats_.lines += s.lines[k].context.size() + s.lines[k].focus.size();
        for (int c0 = c.x0; c0 < c.x0 + c.width; c0 += kColumnsPerUnit)
            units.push_back({k, c0, std::min(c.x0 + c.width, c0 + kColumnsPerUnit)});
    }
    const bool antialiased = !preview;
    models::parallel_for(units.size(), workers, [&](std::size_t u, int worker) {
        const Unit& unit = units[u];
        CachedStrip& c = s.strips[unit.strip];
        auto& column = s.columns[static_cast<std::size_t>(worker)];
        column.resize(2 * (static_cast<std::size_t>(rows) + 2));
        detail::draw_columns(s.lines[unit.strip], rows, g.axis_x[unit.strip],
                             g.axis_x[unit.strip + 1], unit.c0, unit.c1, antialiased, shade,
                             column.data(), c.rgba.data(), c.x0, c.width);
    });
    stats_.items_drawn = (n + stride - 1) / stride;

    // Compose: strips, then axis lines and histograms over them.
    for (const CachedStrip& c : s.strips)
        for (int y = 0; y < rows; ++y)
            std::memcpy(out.at(c.x0, g.top + y),
                        c.rgba.data() + static_cast<std::size_t>(y) * c.width * 4,
                        static_cast<std::size_t>(c.width) * 4);
    draw_axis_lines(g, r.style, out);
    if (r.histogram_bins > 0) {
        // At pixel rows: the preview's coarse bin rows would leave some bars without a row.
        for (std::size_t a = 0; a < r.axes.size(); ++a) {
            detail::Histogram h;
            detail::histogram(bin_rows != rows ? s.pixel_rows[a] : s.axis_rows[a], doi, stride,
                              weight, rows, r.histogram_bins, h);
            draw_histogram(h, g, a, r.style, out);
        }
    }
}

}  // namespace fovea::instruments::explore
