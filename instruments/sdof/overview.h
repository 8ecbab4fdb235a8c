#pragma once
// The signal overview of SDOF: one small sparkline tile per signal, hundreds at once,
// each blurred by its relevance, so that the operator sees at once which signals
// matter while the rest stays readable as context (thesis chapter 6).
// Inputs are plain data the application copies out of the process model (it cannot
// be included from here); the result is a QImage (Format_RGBA8888_Premultiplied).
// Thread contract: an OverviewRenderer belongs to one thread (the GUI thread, or the
// thread of a headless render), which must have created a QGuiApplication (fonts).
// Tiles are painted on the shared pool's threads too (models/parallel.h; QPainter on
// separate QImages, which Qt allows off the GUI thread).

#include <cstdint>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include <QImage>
#include <QRect>

#include "instruments/sdof/blur_function.h"
#include "instruments/sdof/compositor.h"
#include "instruments/sdof/detail/lens_layout.h"
#include "models/quality.h"
#include "models/sample.h"

namespace fovea::instruments::sdof {

struct SignalTile {
    std::string_view name;
    std::string_view unit;
    std::string_view group;  // message, device poll or node (SignalInfo::group); empty:
                             // the name before its last '.'
    double min = -std::numeric_limits<double>::infinity();  // declared range; when not
    double max = std::numeric_limits<double>::infinity();   // finite, the data's range
    std::span<const models::Sample> history;                // oldest first (Ring::read_window)
    models::Quality quality;                                // current quality, staleness included
    float relevance = 1.0f;                                 // r in [0, 1]: the signal's DOI
};

struct OverviewOptions {
    int width = 1920;  // of the panel, pixels
    int height = 1080;
    std::int64_t now_ns = 0;                  // data time at the sparklines' right edge
    std::int64_t window_ns = 60'000'000'000;  // data time a sparkline spans
    int columns = 0;  // 0: chosen so that tiles come out about 1.5 times wider than high
    // At most this many changed tiles are painted per render (0: all), so that a live
    // tick costs the same with 30 or 300 signals arriving: tiles never painted and tiles
    // in focus first, then those that have waited longest; the rest keep their last
    // picture until a later render. A still picture leaves it at 0.
    std::size_t repaint_budget = 0;
    // With more signals than fit a legible grid, tiles of at least this relevance are the
    // focus the lens layout draws large (the blur function's t, so focus is what is sharp).
    float focus_threshold = models::display::BlurParameters{}.threshold;
};

class OverviewRenderer {
  public:
    explicit OverviewRenderer(const CompositorConfig& config = {});

    // Draws every tile sharp and then lets the compositor blur tile i by blur[i]
    // (pixels; from a DepthOfField when animated). blur may be shorter than tiles
    // (the rest are sharp).
    QImage render(std::span<const SignalTile> tiles, std::span<const float> blur,
                  const OverviewOptions& options);
    // A still picture (the headless `fovea render --panel sdof`): b = blur(r), adapted
    // to the calibration, no animation.
    QImage render(std::span<const SignalTile> tiles, const BlurFunction& blur,
                  const Calibration& calibration, const OverviewOptions& options);

    // Geometry of the last render: the tile under a point (-1: none) and tile rects (an
    // empty rect for a signal left out: in a collapsed group, or beyond what fits).
    int tile_at(QPoint p) const;
    const std::vector<QRect>& tile_rects() const { return rects_; }
    const CompositeStats& last_stats() const { return stats_; }
    // Tiles painted by the last render; the others had not changed and were reused.
    std::size_t tiles_painted() const { return painted_; }
    // Changed tiles the budget left for a later render.
    std::size_t tiles_deferred() const { return deferred_; }
    // True when the last render changed nothing (no tile painted, the same blurs and
    // layout) and returned the previous picture without compositing.
    bool reused_frame() const { return reused_; }

  private:
    // Tiles on a grid while its cells stay legible, else detail::lens_layout (grouped by
    // message, focus tiles large, context rows compressed around them).
    void layout(std::span<const SignalTile> tiles, const OverviewOptions& options);
    void grid_layout(std::size_t count, const OverviewOptions& options);
    void paint_labels(QImage& frame) const;

    // What a tile's picture depends on; a tile whose key is unchanged is not painted
    // again (an animation of blur alone costs only the compositing).
    struct TileKey {
        const void* name = nullptr;
        const void* unit = nullptr;
        const void* label =
            nullptr;  // the shown name (grid: the whole name; lens: after its group)
        double min = 0.0, max = 0.0;
        std::size_t samples = 0;
        std::int64_t first_ns = 0, last_ns = 0;
        double last_value = 0.0;
        models::Quality quality;
        bool relevant = false;
        std::int64_t now_ns = 0, window_ns = 0;
        bool operator==(const TileKey&) const = default;
    };
    static TileKey key_of(const SignalTile& tile, const OverviewOptions& options, bool relevant);

    Compositor compositor_;
    int painters_;              // threads that paint tiles, each into its own image
    std::vector<QRect> rects_;  // empty for a signal the lens layout leaves out
    std::vector<std::string_view> tile_labels_;  // the name as the tile shows it
    std::vector<std::string_view> group_names_;  // of the lens layout, by group
    std::vector<detail::LensLabel> labels_;      // the lens layout's headers and counts
    std::vector<QImage> tile_images_;            // reused between frames of the same layout
    std::vector<TileKey> tile_keys_;             // what each tile image shows
    std::vector<TileKey> wanted_keys_;           // what this render asks for
    std::vector<std::uint64_t> painted_at_;      // render count when each tile was painted
    std::uint64_t renders_ = 0;
    std::vector<float> blur_;
    std::vector<float> composited_blur_;  // of the last composite (to skip an unchanged frame)
    std::vector<QRect> composited_rects_;
    std::vector<std::size_t> to_paint_;
    QImage frame_;  // reused when the caller no longer holds the last picture
    CompositeStats stats_;
    std::size_t painted_ = 0;
    std::size_t deferred_ = 0;
    bool reused_ = false;
};

}  // namespace fovea::instruments::sdof
