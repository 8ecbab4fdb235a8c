#include "instruments/sdof/overview.h"

#include <algorithm>
#include <cmath>

#include "instruments/sdof/detail/qimage_view.h"
#include "instruments/sdof/detail/tile_painter.h"
#include "models/parallel.h"

namespace fovea::instruments::sdof {

namespace {
const QColor kPanelBackground{0x1e, 0x20, 0x22};
constexpr double kTileAspect = 1.5;  // width / height a sparkline tile reads best at
}  // namespace

OverviewRenderer::OverviewRenderer(const CompositorConfig& config)
    : compositor_(config), painters_(std::max(1, config.threads)) {}

void OverviewRenderer::layout(std::size_t count, const OverviewOptions& o) {
    rects_.clear();
    if (count == 0 || o.width <= 0 || o.height <= 0) return;
    const int n = static_cast<int>(count);
    int columns = o.columns;
    if (columns <= 0)
        columns = static_cast<int>(
            std::lround(std::sqrt(n * static_cast<double>(o.width) / (o.height * kTileAspect))));
    columns = std::clamp(columns, 1, n);
    const int rows = (n + columns - 1) / columns;
    const int gap = std::clamp(o.width / columns / 30, 2, 6);
    for (int i = 0; i < n; ++i) {
        const int c = i % columns, r = i / columns;
        // Cells share the panel exactly; the gap leaves a dark seam between tiles.
        const int x0 = c * o.width / columns, x1 = (c + 1) * o.width / columns;
        const int y0 = r * o.height / rows, y1 = (r + 1) * o.height / rows;
        rects_.emplace_back(x0 + gap / 2, y0 + gap / 2, std::max(1, x1 - x0 - gap),
                            std::max(1, y1 - y0 - gap));
    }
}

OverviewRenderer::TileKey OverviewRenderer::key_of(const SignalTile& t, const OverviewOptions& o,
                                                   bool relevant) {
    TileKey k;
    // The name's bytes identify the signal as long as the caller keeps its strings, as
    // the registry does; a changed text at the same address only costs a stale name
    // until the next data change.
    k.name = t.name.data();
    k.unit = t.unit.data();
    k.min = t.min;
    k.max = t.max;
    k.samples = t.history.size();
    if (!t.history.empty()) {
        k.first_ns = t.history.front().t_ns;
        k.last_ns = t.history.back().t_ns;
        k.last_value = t.history.back().value;
    }
    k.quality = t.quality;
    k.relevant = relevant;
    k.now_ns = o.now_ns;
    k.window_ns = o.window_ns;
    return k;
}

QImage OverviewRenderer::render(std::span<const SignalTile> tiles, std::span<const float> blur,
                                const OverviewOptions& options) {
    ++renders_;
    layout(tiles.size(), options);
    const QSize size(std::max(1, options.width), std::max(1, options.height));
    const std::size_t n = tiles.size();
    const bool new_frame = frame_.size() != size;
    if (new_frame) frame_ = QImage(size, QImage::Format_RGBA8888_Premultiplied);
    tile_images_.resize(n);
    tile_keys_.resize(n);
    wanted_keys_.resize(n);
    painted_at_.resize(n, 0);
    to_paint_.clear();
    std::size_t must = 0;  // to_paint_[0, must): images without a picture yet
    std::vector<std::size_t> changed;
    for (std::size_t i = 0; i < n; ++i) {
        QImage& img = tile_images_[i];
        const QRect& r = rects_[i];
        const float b = i < blur.size() ? blur[i] : 0.0f;
        wanted_keys_[i] = key_of(tiles[i], options, !(b > 1.0f));
        if (img.size() != r.size() || img.format() != QImage::Format_RGBA8888_Premultiplied) {
            img = QImage(r.size(), QImage::Format_RGBA8888_Premultiplied);
            to_paint_.push_back(i);
            ++must;
        } else if (!(wanted_keys_[i] == tile_keys_[i])) {
            changed.push_back(i);
        }
    }
    std::size_t take = changed.size();
    if (options.repaint_budget > 0) {
        take = std::min(take, options.repaint_budget > must ? options.repaint_budget - must : 0);
        // Focus first (it is what the operator reads), then the longest waiting.
        std::stable_sort(changed.begin(), changed.end(), [&](std::size_t a, std::size_t b) {
            if (wanted_keys_[a].relevant != wanted_keys_[b].relevant)
                return wanted_keys_[a].relevant;
            return painted_at_[a] < painted_at_[b];
        });
    }
    to_paint_.insert(to_paint_.end(), changed.begin(),
                     changed.begin() + static_cast<std::ptrdiff_t>(take));
    deferred_ = changed.size() - take;
    for (std::size_t i : to_paint_) {
        tile_keys_[i] = wanted_keys_[i];
        painted_at_[i] = renders_;
    }
    models::parallel_for(to_paint_.size(), painters_, [&](std::size_t u, int) {
        const std::size_t i = to_paint_[u];
        detail::paint_tile(tile_images_[i], tiles[i], options,
                           {.relevant = tile_keys_[i].relevant});
    });
    painted_ = to_paint_.size();

    std::vector<float> b(n);
    for (std::size_t i = 0; i < n; ++i) b[i] = i < blur.size() ? blur[i] : 0.0f;
    reused_ =
        !new_frame && to_paint_.empty() && b == composited_blur_ && rects_ == composited_rects_;
    if (reused_) return frame_;
    frame_.fill(kPanelBackground);  // detaches if the caller still holds the last picture
    std::vector<Layer> layers;
    layers.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
        layers.push_back({detail::const_view(tile_images_[i]), rects_[i].x(), rects_[i].y(), b[i]});
    stats_ = compositor_.composite(layers, detail::view(frame_));
    composited_blur_ = std::move(b);
    composited_rects_ = rects_;
    return frame_;
}

QImage OverviewRenderer::render(std::span<const SignalTile> tiles, const BlurFunction& blur,
                                const Calibration& calibration, const OverviewOptions& options) {
    std::vector<float> relevance(tiles.size());
    for (std::size_t i = 0; i < tiles.size(); ++i) relevance[i] = tiles[i].relevance;
    const Adapted adapted = adapt(blur, calibration, relevance);
    blur_.resize(tiles.size());
    for (std::size_t i = 0; i < tiles.size(); ++i) blur_[i] = adapted.blur(relevance[i]);
    return render(tiles, blur_, options);
}

int OverviewRenderer::tile_at(QPoint p) const {
    for (std::size_t i = 0; i < rects_.size(); ++i)
        if (rects_[i].contains(p)) return static_cast<int>(i);
    return -1;
}

}  // namespace fovea::instruments::sdof
