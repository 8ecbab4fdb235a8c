#pragma once
// The signal overview of SDOF: one small sparkline tile per signal, hundreds at once,
// each blurred by its relevance, so that the operator sees at once which signals
// matter while the rest stays readable as context (thesis chapter 6).
// Inputs are plain data the application copies out of the process model (it cannot
// be included from here); the result is a QImage (Format_RGBA8888_Premultiplied).
// Thread contract: an OverviewRenderer belongs to one thread (the GUI thread, or the
// thread of a headless render); QImage painting needs no QApplication, only a
// QGuiApplication for fonts.

#include <cstdint>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include <QImage>
#include <QRect>

#include "instruments/sdof/blur_function.h"
#include "instruments/sdof/compositor.h"
#include "models/quality.h"
#include "models/sample.h"

namespace fovea::sdof {

struct SignalTile {
    std::string_view name;
    std::string_view unit;
    double min = -std::numeric_limits<double>::infinity();  // declared range; when not
    double max = std::numeric_limits<double>::infinity();   // finite, the data's range
    std::span<const models::Sample> history;  // oldest first (Ring::read_window)
    models::Quality quality;                  // current quality, staleness included
    float relevance = 1.0f;                   // r in [0, 1]: the signal's DOI
};

struct OverviewOptions {
    int width = 1920;  // of the panel, pixels
    int height = 1080;
    std::int64_t now_ns = 0;                 // data time at the sparklines' right edge
    std::int64_t window_ns = 60'000'000'000;  // data time a sparkline spans
    int columns = 0;  // 0: chosen so that tiles come out about 1.5 times wider than high
};

class OverviewRenderer {
public:
    explicit OverviewRenderer(const CompositorConfig& config = {});

    // Draws every tile sharp and then lets the compositor blur tile i by blur[i]
    // (pixels; from a DepthOfField when animated). blur may be shorter than tiles
    // (the rest are sharp).
    QImage render(std::span<const SignalTile> tiles, std::span<const float> blur, const OverviewOptions& options);
    // A still picture (the headless `fovea render --panel sdof`): b = blur(r), adapted
    // to the calibration, no animation.
    QImage render(std::span<const SignalTile> tiles, const BlurFunction& blur, const Calibration& calibration,
                  const OverviewOptions& options);

    // Geometry of the last render: the tile under a point (-1: none) and tile rects.
    int tile_at(QPoint p) const;
    const std::vector<QRect>& tile_rects() const { return rects_; }
    const CompositeStats& last_stats() const { return stats_; }

private:
    void layout(std::size_t count, const OverviewOptions& options);

    Compositor compositor_;
    std::vector<QRect> rects_;
    std::vector<QImage> tile_images_;  // reused between frames of the same layout
    std::vector<float> blur_;
    CompositeStats stats_;
};

}  // namespace fovea::sdof
