#include "instruments/explore/panel/scatter_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "instruments/explore/panel/plot_labels.h"

namespace fovea::instruments::explore {

ScatterView::ScatterView(QWidget* parent) : QWidget(parent) {
    setMinimumSize(200, 200);
}

void ScatterView::set_table(std::shared_ptr<const ItemTable> table) {
    table_ = std::move(table);
    doi_.reset();
    const std::size_t columns = table_ ? table_->column_count() : 0;
    x_ = 0;
    y_ = columns > 1 ? 1 : 0;
    redraw();
}

void ScatterView::set_columns(std::size_t x, std::size_t y) {
    if (!table_ || x >= table_->column_count() || y >= table_->column_count()) return;
    x_ = x;
    y_ = y;
    redraw();
}

void ScatterView::set_doi(std::shared_ptr<const std::vector<float>> doi) {
    doi_ = std::move(doi);
    redraw();
}

ScatterRequest ScatterView::request() const {
    ScatterRequest r;
    r.table = table_.get();
    if (doi_) r.doi = *doi_;
    r.x = {x_};
    r.y = {y_};
    r.width = std::max(1, width());
    r.height = std::max(1, height());
    return r;
}

ScatterFrame ScatterView::frame() const {
    return table_ ? scatter_frame(request()) : ScatterFrame{};
}

void ScatterView::redraw() {
    if (!table_ || table_->column_count() == 0) {
        picture_ = QImage();
    } else {
        Image image;
        render_scatter(request(), image);
        picture_ = to_qimage(image);
    }
    update();
}

void ScatterView::resizeEvent(QResizeEvent*) {
    redraw();
}

void ScatterView::paintEvent(QPaintEvent*) {
    QPainter p(this);
    const PlotStyle style;
    p.fillRect(rect(), QColor(style.background.r, style.background.g, style.background.b));
    if (picture_.isNull() || !table_) return;
    p.drawImage(QPointF(0, 0), picture_);
    const ScatterFrame f = frame();
    const QColor text(style.axis.r, style.axis.g, style.axis.b);
    p.setPen(text);
    const QRectF area(f.left, f.top, f.width, f.height);
    p.drawRect(area);
    QFont font = p.font();
    font.setPixelSize(11);
    p.setFont(font);
    auto label = [&](std::size_t c) {
        std::string s = table_->name(c);
        if (!table_->unit(c).empty()) s += " [" + table_->unit(c) + "]";
        return QString::fromStdString(s);
    };
    const ValueRange& rx = table_->range(x_);
    const ValueRange& ry = table_->range(y_);
    p.drawText(QRectF(f.left, f.top + f.height + 2, f.width, 14), Qt::AlignCenter, label(x_));
    p.drawText(QRectF(f.left, f.top + f.height + 2, f.width, 14), Qt::AlignLeft,
               QString::fromStdString(value_text(rx.min)));
    p.drawText(QRectF(f.left, f.top + f.height + 2, f.width, 14), Qt::AlignRight,
               QString::fromStdString(value_text(rx.max)));
    p.drawText(
        QRectF(f.left, f.top - 16, f.width, 14), Qt::AlignLeft,
        label(y_) + QString::fromStdString(" " + value_text(ry.min) + " .. " + value_text(ry.max)));
    if (press_ && pointer_) {
        p.setPen(QPen(QColor(168, 224, 255), 1.5, Qt::DashLine));
        p.drawRect(QRectF(*press_, *pointer_).normalized());
    }
}

void ScatterView::mousePressEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton && table_) press_ = pointer_ = event->position();
}

void ScatterView::mouseMoveEvent(QMouseEvent* event) {
    if (!press_) return;
    pointer_ = event->position();
    update();
}

void ScatterView::mouseReleaseEvent(QMouseEvent* event) {
    if (event->button() != Qt::LeftButton || !press_) return;
    const QPointF a = *press_, b = event->position();
    press_.reset();
    pointer_.reset();
    update();
    if (QLineF(a, b).length() < kClickPx || !table_) return;
    const ScatterFrame f = frame();
    const double x0 = f.x_value(a.x()), x1 = f.x_value(b.x());
    const double y0 = f.y_value(a.y()), y1 = f.y_value(b.y());
    if (!std::isfinite(x0) || !std::isfinite(x1) || !std::isfinite(y0) || !std::isfinite(y1))
        return;  // a constant column
    auto range = [](const std::string& signal, double lo, double hi) {
        BrushNode n;
        n.kind = BrushNode::Kind::Range;
        n.signal_names = {signal};
        n.lo = std::min(lo, hi);
        n.hi = std::max(lo, hi);
        return n;
    };
    BrushNode x = range(table_->name(x_), x0, x1), y = range(table_->name(y_), y0, y1);
    const std::string name = composite_name(
        BrushNode::Kind::And,
        {fmt::format("{} {}..{}", x.signal_names[0], value_text(x.lo), value_text(x.hi)),
         fmt::format("{} {}..{}", y.signal_names[0], value_text(y.lo), value_text(y.hi))});
    BrushNode both;
    both.kind = BrushNode::Kind::And;
    both.operands = {std::move(x), std::move(y)};
    Q_EMIT brush_drawn(both, name, event->modifiers());
}

}  // namespace fovea::instruments::explore
