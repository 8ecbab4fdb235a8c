#pragma once
// The overview panel widget: shows the image an OverviewRenderer made and reports the
// pointer, so the application can raise the DOI of the signal under it and restart
// SDOF's auto-focus idle time. It never renders itself (paint only blits): the
// application renders on its display tick, and again while DepthOfField::animating().
// GUI thread only.

#include <vector>

#include <QImage>
#include <QRect>
#include <QWidget>

namespace fovea::instruments::sdof {

class OverviewPanel : public QWidget {
    Q_OBJECT
  public:
    explicit OverviewPanel(QWidget* parent = nullptr);

    // The rendered panel and its tile rectangles (OverviewRenderer::tile_rects()).
    void set_image(QImage image, std::vector<QRect> tiles);
    const QImage& image() const { return image_; }
    int hovered() const { return hovered_; }
    QSize sizeHint() const override;

  Q_SIGNALS:
    void tileHovered(int index);  // -1 when the pointer leaves every tile
    void tileClicked(int index);
    void activity();  // the operator moved, clicked or scrolled: not idle

  protected:
    void paintEvent(QPaintEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void leaveEvent(QEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;

  private:
    int tile_at(QPoint widget_pos) const;

    QImage image_;
    std::vector<QRect> tiles_;
    int hovered_ = -1;
};

}  // namespace fovea::instruments::sdof
