#pragma once
// The interactive explore panel (thesis chapter 5; issue #22 items 2, 3 and 5): the
// parallel-coordinates plot of an item table, drawn on a render thread (preview while
// the operator interacts, full quality 250 ms after the last change), with
//   - axes dragged by their names to reorder, flipped by a double-click, scaled by the
//     wheel over them (Shift+wheel pans), and flipped, removed, duplicated, added and
//     reset from their context menu, which also sets the mapping for all axes;
//   - brushes drawn with the mouse: a drag along an axis is a range brush (with Alt a
//     smooth one, falling off over half the drawn range), a drag across the strip
//     between two axes an angular brush (the drawn angle +- 5 degrees); with Shift the
//     new brush is or-ed with the current one, with Ctrl and-ed (Lukasiewicz, brush.h),
//     and named from its parts; the context menu negates or deletes the current brush;
//   - detail on demand: the line nearest the pointer is outlined with its time and values;
//   - the item at the replay cursor highlighted (set_cursor_time).
// The current brush gives every item its DOI (doi()); brushes are plain expressions, so
// the owner saves them as [[brush]] tables.
// Thread contract: GUI thread; the render thread never touches the widget (finished
// pictures are posted back).

#include <QPointF>
#include <QWidget>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "instruments/explore/axes.h"
#include "instruments/explore/brush.h"
#include "instruments/explore/geometry.h"
#include "instruments/explore/hit_test.h"
#include "instruments/explore/item_table.h"
#include "instruments/explore/plot_renderer.h"

class QTimer;

namespace fovea::instruments::explore {

class RenderWorker;

struct NamedBrush {
    std::string name;
    BrushNode node;
};

class ExploreView : public QWidget {
    Q_OBJECT
  public:
    explicit ExploreView(QWidget* parent = nullptr);
    ~ExploreView() override;

    // Shows `table` with one axis per column, in order; brushes stay.
    void set_table(std::shared_ptr<const ItemTable> table);
    const std::vector<AxisView>& axes() const { return axes_; }
    void set_axes(std::vector<AxisView> axes);
    Mapping mapping() const { return mapping_; }
    void set_mapping(Mapping mapping);

    // A brush naming a signal the table lacks gives no focus while it is current.
    void set_brushes(std::vector<NamedBrush> brushes, int current);
    const std::vector<NamedBrush>& brushes() const { return brushes_; }
    int current_brush() const { return current_; }  // -1: none
    void set_current_brush(int index);
    void remove_brush(int index);
    void negate_current_brush();
    // A brush drawn elsewhere (the linked scatterplot), combined with the current one as
    // the panel's own gestures are (Shift: or, Ctrl: and), then current.
    void add_drawn_brush(BrushNode drawn, std::string name, Qt::KeyboardModifiers modifiers);
    // Per item, from the current brush (empty: no focus).
    std::span<const float> doi() const { return doi_ ? *doi_ : std::span<const float>(); }
    std::shared_ptr<const std::vector<float>> shared_doi() const { return doi_; }

    void set_cursor_time(std::int64_t t_ns);
    std::optional<std::size_t> hovered_item() const { return hovered_; }
    // Pictures shown so far and the quality of the last one (tests, status).
    std::uint64_t frames_shown() const { return frames_shown_; }
    Quality shown_quality() const { return shown_quality_; }
    // The picture shown is the newest one asked for, at full quality.
    bool settled() const;
    // Where the plot lies in the widget (logical pixels): tests and the owner's hit tests.
    PlotGeometry geometry_now() const;

  Q_SIGNALS:
    void brushes_changed();
    void focus_changed();
    void frame_shown();

  protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void contextMenuEvent(QContextMenuEvent* event) override;
    void leaveEvent(QEvent* event) override;

  private:
    // A drag in progress: what was pressed, where, and where the pointer is now.
    struct Drag {
        PlotHit hit;
        QPointF from, to;
        bool moved = false;
    };
    void changed();  // the picture is out of date: preview now, full when idle
    void submit(Quality quality);
    void show_frame(std::uint64_t generation, Quality quality, QImage image);
    void evaluate_focus(const BrushNode* node);
    std::optional<BrushNode> drawn_brush(Qt::KeyboardModifiers modifiers) const;
    NamedBrush combined(BrushNode drawn, std::string name, Qt::KeyboardModifiers modifiers) const;
    static std::string drawn_name(const BrushNode& node);
    void add_brush(BrushNode node, std::string name);
    void update_hover(QPointF at);
    void axis_menu(std::size_t axis, QPoint global);
    void paint_overlays(class QPainter& painter, const PlotGeometry& g,
                        std::span<const AxisMap> maps) const;

    std::shared_ptr<const ItemTable> table_;
    std::vector<AxisView> axes_;
    Mapping mapping_ = Mapping::MinMax;
    std::vector<NamedBrush> brushes_;
    int current_ = -1;
    std::shared_ptr<const std::vector<float>> doi_;
    std::uint64_t table_version_ = 0, doi_version_ = 0;
    std::optional<std::int64_t> cursor_ns_;
    std::optional<std::size_t> hovered_;
    QPointF hover_at_;
    std::optional<Drag> drag_;

    std::uint64_t generation_ = 0, shown_generation_ = 0, frames_shown_ = 0;
    Quality shown_quality_ = Quality::Preview;
    QImage picture_;
    QTimer* idle_ = nullptr;
    std::unique_ptr<RenderWorker> worker_;  // last: joined first
};

}  // namespace fovea::instruments::explore
