#include "instruments/explore/panel/explore_view.h"

#include <QContextMenuEvent>
#include <QMenu>
#include <QMouseEvent>
#include <QPainter>
#include <QTimer>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "instruments/explore/brush_eval.h"
#include "instruments/explore/hit_test.h"
#include "instruments/explore/panel/plot_labels.h"
#include "instruments/explore/panel/render_worker.h"

namespace fovea::instruments::explore {

namespace {

constexpr int kIdleMs = 250;  // full quality this long after the last change
const PlotMargins kMargins{.left = 56, .right = 56, .top = 44, .bottom = 30};

PlotMargins scaled(PlotMargins m, double dpr) {
    auto s = [&](int v) { return static_cast<int>(std::lround(v * dpr)); };
    return {s(m.left), s(m.right), s(m.top), s(m.bottom)};
}

}  // namespace

ExploreView::ExploreView(QWidget* parent) : QWidget(parent), idle_(new QTimer(this)) {
    setMouseTracking(true);
    setMinimumSize(320, 200);
    idle_->setSingleShot(true);
    idle_->setInterval(kIdleMs);
    connect(idle_, &QTimer::timeout, this, [this] { submit(Quality::Full); });
    worker_ = std::make_unique<RenderWorker>(
        [this](std::uint64_t generation, Quality quality, Image image) {
            QImage picture = to_qimage(image);
            // Queued to the GUI thread; dropped by Qt if the widget is gone by then.
            QMetaObject::invokeMethod(
                this,
                [this, generation, quality, picture = std::move(picture)]() mutable {
                    show_frame(generation, quality, std::move(picture));
                },
                Qt::QueuedConnection);
        });
}

ExploreView::~ExploreView() {
    worker_.reset();  // no picture is drawn for a half-destroyed widget
}

PlotGeometry ExploreView::geometry_now() const {
    return plot_geometry(width(), height(), axes_.size(), kMargins);
}

bool ExploreView::settled() const {
    return shown_quality_ == Quality::Full && shown_generation_ == generation_ &&
           !idle_->isActive();
}

void ExploreView::set_table(std::shared_ptr<const ItemTable> table) {
    table_ = std::move(table);
    axes_.clear();
    for (std::size_t c = 0; table_ && c < table_->column_count(); ++c) axes_.push_back({c});
    ++table_version_;
    hovered_.reset();
    set_current_brush(current_);
}

void ExploreView::set_axes(std::vector<AxisView> axes) {
    axes_ = std::move(axes);
    hovered_.reset();
    changed();
}

void ExploreView::set_mapping(Mapping mapping) {
    mapping_ = mapping;
    changed();
}

void ExploreView::set_brushes(std::vector<NamedBrush> brushes, int current) {
    brushes_ = std::move(brushes);
    Q_EMIT brushes_changed();
    set_current_brush(current);
}

void ExploreView::set_current_brush(int index) {
    current_ = index >= 0 && index < static_cast<int>(brushes_.size()) ? index : -1;
    evaluate_focus(current_ >= 0 ? &brushes_[static_cast<std::size_t>(current_)].node : nullptr);
    Q_EMIT focus_changed();
    changed();
}

void ExploreView::remove_brush(int index) {
    if (index < 0 || index >= static_cast<int>(brushes_.size())) return;
    brushes_.erase(brushes_.begin() + index);
    Q_EMIT brushes_changed();
    set_current_brush(current_ == index ? -1 : current_ - (current_ > index ? 1 : 0));
}

void ExploreView::negate_current_brush() {
    if (current_ < 0) return;
    const NamedBrush& b = brushes_[static_cast<std::size_t>(current_)];
    BrushNode node{.kind = BrushNode::Kind::Not, .operands = {b.node}};
    add_brush(std::move(node), composite_name(BrushNode::Kind::Not, {b.name}));
}

void ExploreView::set_cursor_time(std::int64_t t_ns) {
    cursor_ns_ = t_ns;
    update();  // the cursor is painted over the picture
}

void ExploreView::evaluate_focus(const BrushNode* node) {
    doi_.reset();
    ++doi_version_;
    if (!node || !table_) return;
    const auto bound = BoundBrush::bind(*node, *table_);
    if (!bound) return;  // a brush over signals this table does not have: no focus
    doi_ = std::make_shared<const std::vector<float>>(bound->evaluate(*table_));
}

void ExploreView::changed() {
    submit(Quality::Preview);
    idle_->start();
    update();
}

void ExploreView::submit(Quality quality) {
    if (!table_ || axes_.empty() || width() <= 0 || height() <= 0) return;
    const double dpr = devicePixelRatioF();
    RenderJob job{.table = table_, .doi = doi_, .generation = ++generation_};
    PlotRequest& r = job.request;
    r.table_version = table_version_;
    r.doi_version = doi_version_;
    r.axes = axes_;
    r.mapping = mapping_;
    r.width = static_cast<int>(std::lround(width() * dpr));
    r.height = static_cast<int>(std::lround(height() * dpr));
    r.margins = scaled(kMargins, dpr);
    r.quality = quality;
    worker_->submit(std::move(job));
}

void ExploreView::show_frame(std::uint64_t generation, Quality quality, QImage image) {
    if (generation < shown_generation_) return;  // a newer picture is already shown
    shown_generation_ = generation;
    shown_quality_ = quality;
    picture_ = std::move(image);
    picture_.setDevicePixelRatio(devicePixelRatioF());
    ++frames_shown_;
    update();
    Q_EMIT frame_shown();
}

void ExploreView::resizeEvent(QResizeEvent*) {
    changed();
}

void ExploreView::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    const PlotStyle style;
    painter.fillRect(rect(), QColor(style.background.r, style.background.g, style.background.b));
    if (!picture_.isNull()) painter.drawImage(QPointF(0, 0), picture_);
    if (!table_ || axes_.empty()) return;
    const PlotGeometry g = geometry_now();
    const auto maps = axis_maps(*table_, axes_, mapping_);
    PlotLabels labels;
    if (current_ >= 0) labels.brushes = {brushes_[static_cast<std::size_t>(current_)].name};
    if (cursor_ns_) {
        labels.current_item = table_->item_at(*cursor_ns_);
        labels.caption = fmt::format("{:.3f} s", static_cast<double>(*cursor_ns_) * 1e-9);
    }
    labels.caption +=
        fmt::format("{}{} items{}", labels.caption.empty() ? "" : ", ", table_->size(),
                    shown_quality_ == Quality::Preview ? " (preview)" : "");
    paint_plot_labels(painter, g, *table_, axes_, maps, style, labels);
    paint_overlays(painter, g, maps);
}

// The current brush's ranges on their axes, the draft of a drag, the drop place of a
// dragged axis, and the hovered line with its detail.
void ExploreView::paint_overlays(QPainter& p, const PlotGeometry& g,
                                 std::span<const AxisMap> maps) const {
    p.save();
    p.setRenderHint(QPainter::Antialiasing, true);
    const QColor mark(168, 224, 255, 90), edge(168, 224, 255);
    auto range_box = [&](std::size_t a, double lo, double hi) {
        const double y0 = g.y_of(std::clamp(maps[a].height(hi), 0.0, 1.0));
        const double y1 = g.y_of(std::clamp(maps[a].height(lo), 0.0, 1.0));
        const QRectF box(g.axis_x[a] - 5, std::min(y0, y1), 10, std::abs(y1 - y0));
        p.fillRect(box, mark);
        p.setPen(edge);
        p.drawRect(box);
    };
    if (current_ >= 0) {
        std::vector<const BrushNode*> open{&brushes_[static_cast<std::size_t>(current_)].node};
        while (!open.empty()) {
            const BrushNode* n = open.back();
            open.pop_back();
            for (const auto& child : n->operands) open.push_back(&child);
            if (n->kind != BrushNode::Kind::Range) continue;
            for (std::size_t a = 0; a < axes_.size(); ++a)
                if (table_->name(axes_[a].column) == n->signal_names[0])
                    range_box(a, n->lo - n->falloff, n->hi + n->falloff);
        }
    }
    if (drag_ && drag_->moved) {
        p.setPen(QPen(edge, 1.5, Qt::DashLine));
        if (drag_->hit.part == PlotHit::Part::Axis) {
            const double x = g.axis_x[drag_->hit.axis];
            p.drawRect(QRectF(QPointF(x - 6, drag_->from.y()), QPointF(x + 6, drag_->to.y())));
        } else if (drag_->hit.part == PlotHit::Part::Strip) {
            p.drawLine(drag_->from, drag_->to);
        } else if (drag_->hit.part == PlotHit::Part::AxisName) {
            const std::size_t gap = drop_gap(g, drag_->to.x());
            const double x = gap == 0                 ? g.axis_x.front() - 20
                             : gap >= g.axis_x.size() ? g.axis_x.back() + 20
                                                      : (g.axis_x[gap - 1] + g.axis_x[gap]) / 2;
            p.drawLine(QPointF(x, g.top), QPointF(x, g.top + g.rows));
        }
    }
    if (hovered_ && *hovered_ < table_->size()) {
        QPolygonF line;
        std::string text =
            fmt::format("{:.3f} s", static_cast<double>(table_->time(*hovered_)) * 1e-9);
        for (std::size_t a = 0; a < axes_.size(); ++a) {
            const double v = table_->column(axes_[a].column)[*hovered_];
            line << QPointF(g.axis_x[a], g.y_of(std::clamp(maps[a].height(v), 0.0, 1.0)));
            text += fmt::format("\n{} = {} {}", table_->name(axes_[a].column), value_text(v),
                                table_->unit(axes_[a].column));
        }
        p.setPen(QPen(QColor(255, 255, 255), 1.0, Qt::DashLine));
        p.drawPolyline(line);
        const QString detail = QString::fromStdString(text);
        QRectF box = p.boundingRect(QRectF(0, 0, 400, 400), Qt::AlignLeft, detail);
        box.moveTopLeft(hover_at_ + QPointF(14, 14));
        if (box.right() > width()) box.moveRight(hover_at_.x() - 14);
        if (box.bottom() > height()) box.moveBottom(hover_at_.y() - 14);
        p.fillRect(box.adjusted(-4, -3, 4, 3), QColor(20, 22, 27, 230));
        p.setPen(QColor(230, 232, 236));
        p.drawText(box, Qt::AlignLeft, detail);
    }
    p.restore();
}

}  // namespace fovea::instruments::explore
