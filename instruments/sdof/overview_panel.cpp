#include "instruments/sdof/overview_panel.h"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

namespace fovea::instruments::sdof {

OverviewPanel::OverviewPanel(QWidget* parent) : QWidget(parent) {
    setMouseTracking(true);
    setAttribute(Qt::WA_OpaquePaintEvent);
}

void OverviewPanel::set_image(QImage image, std::vector<QRect> tiles) {
    image_ = std::move(image);
    tiles_ = std::move(tiles);
    update();
}

QSize OverviewPanel::sizeHint() const {
    return image_.isNull() ? QSize(960, 540) : image_.size();
}

// The image is drawn at its own size in the top-left corner (the application renders
// it at the widget's size), the rest cleared.
void OverviewPanel::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), QColor(0x1e, 0x20, 0x22));
    if (!image_.isNull()) p.drawImage(QPoint(0, 0), image_);
}

int OverviewPanel::tile_at(QPoint pos) const {
    for (std::size_t i = 0; i < tiles_.size(); ++i)
        if (tiles_[i].contains(pos)) return static_cast<int>(i);
    return -1;
}

void OverviewPanel::mouseMoveEvent(QMouseEvent* event) {
    Q_EMIT activity();
    const int tile = tile_at(event->position().toPoint());
    if (tile != hovered_) {
        hovered_ = tile;
        Q_EMIT tileHovered(tile);
    }
}

void OverviewPanel::mousePressEvent(QMouseEvent* event) {
    Q_EMIT activity();
    const int tile = tile_at(event->position().toPoint());
    if (tile >= 0 && event->button() == Qt::LeftButton) Q_EMIT tileClicked(tile);
}

void OverviewPanel::leaveEvent(QEvent*) {
    if (hovered_ != -1) {
        hovered_ = -1;
        Q_EMIT tileHovered(-1);
    }
}

void OverviewPanel::wheelEvent(QWheelEvent* event) {
    Q_EMIT activity();
    event->ignore();
}

}  // namespace fovea::instruments::sdof
