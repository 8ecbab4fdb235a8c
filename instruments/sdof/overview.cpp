#include "instruments/sdof/overview.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <QFont>
#include <QFontMetrics>
#include <QPainter>

#include "instruments/sdof/detail/qimage_view.h"
#include "instruments/sdof/detail/tile_painter.h"
#include "models/parallel.h"

namespace fovea::instruments::sdof {

namespace {
const QColor kPanelBackground{0x1e, 0x20, 0x22};
const QColor kTileBackground{0x2a, 0x2c, 0x2f};  // tile_painter.cpp's context greys
const QColor kTileFrame{0x4a, 0x4d, 0x52};
const QColor kHeaderText{0x9a, 0x9e, 0xa4};
constexpr double kTileAspect = 1.5;  // width / height a sparkline tile reads best at
// Grid cells smaller than this no longer read (names cut to a dozen characters, the
// sparkline a few pixels high under 8-pixel text): the lens layout takes over.
constexpr int kGridMinWidth = 90;
constexpr int kGridMinHeight = 48;

// A signal's message, poll or node; for a signal without one, its name before the last
// '.' ("" without one).
std::string_view group_of(const SignalTile& tile) {
    if (!tile.group.empty()) return tile.group;
    const std::size_t dot = tile.name.rfind('.');
    return dot == std::string_view::npos ? std::string_view() : tile.name.substr(0, dot);
}

QFont label_font(bool bold) {
    QFont f("DejaVu Sans");
    f.setPixelSize(9);
    f.setBold(bold);
    return f;
}
}  // namespace

OverviewRenderer::OverviewRenderer(const CompositorConfig& config)
    : compositor_(config), painters_(std::max(1, config.threads)) {}

void OverviewRenderer::layout(std::span<const SignalTile> tiles, const OverviewOptions& o) {
    rects_.clear();
    labels_.clear();
    group_names_.clear();
    tile_labels_.assign(tiles.size(), std::string_view());
    if (tiles.empty() || o.width <= 0 || o.height <= 0) return;
    grid_layout(tiles.size(), o);
    if (o.columns > 0 ||
        (rects_[0].width() + 2 >= kGridMinWidth && rects_[0].height() + 2 >= kGridMinHeight))
        return;
    std::vector<detail::LensTile> lens(tiles.size());
    std::unordered_map<std::string_view, std::size_t> group_index;
    for (std::size_t i = 0; i < tiles.size(); ++i) {
        const std::string_view group = group_of(tiles[i]);
        const auto [at, added] = group_index.try_emplace(group, group_names_.size());
        if (added) group_names_.push_back(group);
        lens[i] = {.group = at->second,
                   .focus = tiles[i].relevance >= o.focus_threshold,
                   .relevance = tiles[i].relevance};
        // Under its group's header a tile shows the rest of its name.
        const std::string_view name = tiles[i].name;
        if (!group.empty() && name.size() > group.size() + 1 && name.starts_with(group) &&
            name[group.size()] == '.')
            tile_labels_[i] = name.substr(group.size() + 1);
    }
    detail::LensLayout placed = detail::lens_layout(lens, group_names_.size(), {o.width, o.height});
    rects_ = std::move(placed.tiles);
    labels_ = std::move(placed.labels);
}

void OverviewRenderer::grid_layout(std::size_t count, const OverviewOptions& o) {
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
    const std::size_t n = tiles.size();
    std::vector<float> b(n);
    for (std::size_t i = 0; i < n; ++i) b[i] = i < blur.size() ? blur[i] : 0.0f;
    layout(tiles, options);
    const QSize size(std::max(1, options.width), std::max(1, options.height));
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
        if (r.isEmpty()) continue;  // left out by the lens layout
        wanted_keys_[i] = key_of(tiles[i], options, !(b[i] > 1.0f));
        wanted_keys_[i].label = tile_labels_[i].data();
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
        std::stable_sort(changed.begin(), changed.end(), [&](std::size_t x, std::size_t y) {
            if (wanted_keys_[x].relevant != wanted_keys_[y].relevant)
                return wanted_keys_[x].relevant;
            return painted_at_[x] < painted_at_[y];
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
                           {.relevant = tile_keys_[i].relevant, .label = tile_labels_[i]});
    });
    painted_ = to_paint_.size();

    reused_ =
        !new_frame && to_paint_.empty() && b == composited_blur_ && rects_ == composited_rects_;
    if (reused_) return frame_;
    frame_.fill(kPanelBackground);  // detaches if the caller still holds the last picture
    std::vector<Layer> layers;
    layers.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
        if (!rects_[i].isEmpty())
            layers.push_back(
                {detail::const_view(tile_images_[i]), rects_[i].x(), rects_[i].y(), b[i]});
    stats_ = compositor_.composite(layers, detail::view(frame_));
    paint_labels(frame_);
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
    OverviewOptions focused = options;
    focused.focus_threshold = blur.threshold;
    return render(tiles, blur_, focused);
}

// Sharp, as the text of the focus: headers say where the signals are, blurred or not.
void OverviewRenderer::paint_labels(QImage& frame) const {
    if (labels_.empty()) return;
    QPainter p(&frame);
    p.setRenderHint(QPainter::TextAntialiasing, true);
    const QFont name_font = label_font(true), count_font = label_font(false);
    const QFontMetrics metrics(name_font);
    for (const detail::LensLabel& l : labels_) {
        const std::string_view group = l.group < group_names_.size() ? group_names_[l.group] : "";
        QString name = QString::fromUtf8(group.data(), static_cast<int>(group.size()));
        if (name.isEmpty()) name = QStringLiteral("other signals");
        QRect text = l.rect.adjusted(2, 0, -2, 0);
        if (l.kind == detail::LensLabel::Kind::More) {
            p.setFont(count_font);
            p.setPen(kHeaderText);
            p.drawText(text, Qt::AlignLeft | Qt::AlignVCenter,
                       QStringLiteral("+%1 signals not shown: enlarge the panel").arg(l.count));
            continue;
        }
        if (l.kind == detail::LensLabel::Kind::Folded)
            name = QStringLiteral("+%1 more").arg(l.count);
        if (l.kind != detail::LensLabel::Kind::Header) {
            p.setPen(QPen(kTileFrame, 1.0));
            p.setBrush(kTileBackground);
            p.drawRect(QRectF(l.rect).adjusted(0.5, 0.5, -0.5, -0.5));
            const QString count =
                l.kind == detail::LensLabel::Kind::Folded ? QString() : QString::number(l.count);
            p.setFont(count_font);
            p.setPen(kHeaderText);
            p.drawText(text.adjusted(3, 0, -3, 0), Qt::AlignRight | Qt::AlignVCenter, count);
            text.setRight(text.right() - QFontMetrics(count_font).horizontalAdvance(count) - 8);
            text.setLeft(text.left() + 3);
        }
        p.setFont(name_font);
        p.setPen(kHeaderText);
        p.drawText(text, Qt::AlignLeft | Qt::AlignVCenter,
                   metrics.elidedText(name, Qt::ElideMiddle, text.width()));
    }
}

int OverviewRenderer::tile_at(QPoint p) const {
    for (std::size_t i = 0; i < rects_.size(); ++i)
        if (rects_[i].contains(p)) return static_cast<int>(i);
    return -1;
}

}  // namespace fovea::instruments::sdof
