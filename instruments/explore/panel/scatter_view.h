#pragma once
// The linked scatterplot of two of the explore panel's columns (issue #22 item 2): the
// same items and the same focus as the parallel coordinates (scatter.h draws it), the
// columns' names and end values on its axes, and a rectangle dragged over it offered as
// a brush, and(range(X, ...), range(Y, ...)), to the panel that owns the brushes.
// Drawn on the GUI thread: a pass over the items and one over the pixels (about 10 ms at
// 10^6 items), redrawn only when the items, the focus, the columns or the size change.
// Thread contract: GUI thread.

#include <QImage>
#include <QPointF>
#include <QWidget>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "instruments/explore/brush.h"
#include "instruments/explore/item_table.h"
#include "instruments/explore/scatter.h"

namespace fovea::instruments::explore {

class ScatterView : public QWidget {
    Q_OBJECT
  public:
    explicit ScatterView(QWidget* parent = nullptr);

    void set_table(std::shared_ptr<const ItemTable> table);
    void set_columns(std::size_t x, std::size_t y);
    std::size_t x_column() const { return x_; }
    std::size_t y_column() const { return y_; }
    void set_doi(std::shared_ptr<const std::vector<float>> doi);
    ScatterFrame frame() const;

  Q_SIGNALS:
    // A rectangle was dragged: the brush it draws, its name, and the modifiers held at
    // release (the panel combines it with its current brush as for its own gestures).
    void brush_drawn(const BrushNode& brush, const std::string& name,
                     Qt::KeyboardModifiers modifiers);

  protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;

  private:
    ScatterRequest request() const;
    void redraw();

    std::shared_ptr<const ItemTable> table_;
    std::shared_ptr<const std::vector<float>> doi_;
    std::size_t x_ = 0, y_ = 1;
    QImage picture_;
    std::optional<QPointF> press_, pointer_;
};

}  // namespace fovea::instruments::explore
