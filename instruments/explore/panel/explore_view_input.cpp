// The explore panel's mouse and menus (explore_view.h says what each gesture does).
#include <QContextMenuEvent>
#include <QMenu>
#include <QMouseEvent>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "instruments/explore/hit_test.h"
#include "instruments/explore/panel/explore_view.h"
#include "instruments/explore/panel/plot_labels.h"

namespace fovea::instruments::explore {

namespace {

constexpr double kHoverPx = 4;          // detail for a line this close to the pointer
constexpr double kSmoothFalloff = 0.5;  // Alt: a smooth brush, falling off over half its range
constexpr double kWheelZoom = 1.25;     // per wheel step
constexpr double kWheelPan = 0.05;      // axis heights per Shift+wheel step

}  // namespace

void ExploreView::mousePressEvent(QMouseEvent* event) {
    if (event->button() != Qt::LeftButton || !table_ || axes_.empty()) return;
    const PlotHit hit = hit_test(geometry_now(), event->position().x(), event->position().y());
    if (hit.part == PlotHit::Part::None) return;
    drag_ = Drag{hit, event->position(), event->position()};
}

void ExploreView::mouseMoveEvent(QMouseEvent* event) {
    if (!drag_) {
        update_hover(event->position());
        return;
    }
    drag_->to = event->position();
    drag_->moved = drag_->moved || QLineF(drag_->from, drag_->to).length() >= kClickPx;
    if (!drag_->moved) return;
    if (drag_->hit.part != PlotHit::Part::AxisName) {
        // Live brushing: the focus follows the draft (2 ms per 10^6 items).
        auto drawn = drawn_brush(event->modifiers());
        if (drawn) {
            const NamedBrush draft = combined(std::move(*drawn), {}, event->modifiers());
            evaluate_focus(&draft.node);
        } else {
            evaluate_focus(nullptr);
        }
        changed();
    }
    update();
}

void ExploreView::mouseReleaseEvent(QMouseEvent* event) {
    if (event->button() != Qt::LeftButton || !drag_) return;
    if (!drag_->moved) {
        drag_.reset();
        return;
    }
    if (drag_->hit.part == PlotHit::Part::AxisName) {
        auto axes = axes_;
        move_axis(axes, drag_->hit.axis, drop_gap(geometry_now(), drag_->to.x()));
        drag_.reset();
        set_axes(std::move(axes));
        return;
    }
    auto drawn = drawn_brush(event->modifiers());
    drag_.reset();
    if (drawn) {
        std::string name = drawn_name(*drawn);
        add_drawn_brush(std::move(*drawn), std::move(name), event->modifiers());
    } else {
        set_current_brush(current_);  // back to the current brush's focus
    }
}

void ExploreView::mouseDoubleClickEvent(QMouseEvent* event) {
    const PlotHit hit = hit_test(geometry_now(), event->position().x(), event->position().y());
    if (hit.part != PlotHit::Part::AxisName) return;
    drag_.reset();
    auto axes = axes_;
    axes[hit.axis].flipped = !axes[hit.axis].flipped;
    set_axes(std::move(axes));
}

void ExploreView::wheelEvent(QWheelEvent* event) {
    const PlotHit hit = hit_test(geometry_now(), event->position().x(), event->position().y());
    if (hit.part != PlotHit::Part::Axis && hit.part != PlotHit::Part::AxisName) return;
    const double steps = event->angleDelta().y() / 120.0;
    if (steps == 0) return;
    auto axes = axes_;
    AxisView& a = axes[hit.axis];
    if (event->modifiers() & Qt::ShiftModifier)
        a.pan += kWheelPan * steps;
    else
        a.scale *= std::pow(kWheelZoom, steps);
    set_axes(std::move(axes));
    event->accept();
}

void ExploreView::leaveEvent(QEvent*) {
    if (hovered_) update();
    hovered_.reset();
}

void ExploreView::update_hover(QPointF at) {
    hover_at_ = at;
    const PlotGeometry g = geometry_now();
    const PlotHit hit = hit_test(g, at.x(), at.y(), 0.0);
    std::optional<std::size_t> item;
    if (hit.part == PlotHit::Part::Strip && table_) {
        const auto maps = axis_maps(*table_, axes_, mapping_);
        item = nearest_item(*table_, axes_, maps, hit.axis, hit.fraction, hit.height,
                            kHoverPx / g.rows);
    }
    if (item != hovered_ || item) update();
    hovered_ = item;
}

// The brush the drag in progress draws, alone.
std::optional<BrushNode> ExploreView::drawn_brush(Qt::KeyboardModifiers modifiers) const {
    if (!drag_ || !table_) return std::nullopt;
    const PlotGeometry g = geometry_now();
    const auto maps = axis_maps(*table_, axes_, mapping_);
    const double h0 = g.height_at(drag_->from.y()), h1 = g.height_at(drag_->to.y());
    if (drag_->hit.part == PlotHit::Part::Axis)
        return drawn_range(*table_, axes_, maps, drag_->hit.axis, h0, h1,
                           modifiers & Qt::AltModifier ? kSmoothFalloff : 0.0);
    if (drag_->hit.part != PlotHit::Part::Strip) return std::nullopt;
    const std::size_t s = drag_->hit.axis;
    const double width = g.axis_x[s + 1] - g.axis_x[s];
    return drawn_angle(*table_, axes_, maps, s, (drag_->from.x() - g.axis_x[s]) / width, h0,
                       (drag_->to.x() - g.axis_x[s]) / width, h1);
}

// A drawn brush with the current one, as the modifiers say (Shift: or, Ctrl: and), and
// its name: "coolant 80..95", "speed/torque -10..0 deg", or the parts' names.
NamedBrush ExploreView::combined(BrushNode drawn, std::string name,
                                 Qt::KeyboardModifiers modifiers) const {
    const bool do_or = modifiers & Qt::ShiftModifier, do_and = modifiers & Qt::ControlModifier;
    if (current_ < 0 || (!do_or && !do_and)) return {std::move(name), std::move(drawn)};
    const NamedBrush& current = brushes_[static_cast<std::size_t>(current_)];
    const auto kind = do_and ? BrushNode::Kind::And : BrushNode::Kind::Or;
    return {composite_name(kind, {current.name, name}),
            BrushNode{.kind = kind, .operands = {current.node, std::move(drawn)}}};
}

std::string ExploreView::drawn_name(const BrushNode& n) {
    if (n.kind == BrushNode::Kind::Angle)
        return fmt::format("{}/{} {}..{} deg", n.signal_names[0], n.signal_names[1],
                           value_text(n.lo), value_text(n.hi));
    return fmt::format("{} {}..{}", n.signal_names[0], value_text(n.lo), value_text(n.hi));
}

void ExploreView::add_drawn_brush(BrushNode drawn, std::string name,
                                  Qt::KeyboardModifiers modifiers) {
    NamedBrush b = combined(std::move(drawn), std::move(name), modifiers);
    add_brush(std::move(b.node), std::move(b.name));
}

void ExploreView::add_brush(BrushNode node, std::string name) {
    std::string unique = name;
    for (int n = 2; std::any_of(brushes_.begin(), brushes_.end(),
                                [&](const NamedBrush& b) { return b.name == unique; });
         ++n)
        unique = fmt::format("{} ({})", name, n);
    brushes_.push_back({std::move(unique), std::move(node)});
    Q_EMIT brushes_changed();
    set_current_brush(static_cast<int>(brushes_.size()) - 1);
}

void ExploreView::contextMenuEvent(QContextMenuEvent* event) {
    if (!table_ || axes_.empty()) return;
    const QPointF at = event->pos();
    const PlotHit hit = hit_test(geometry_now(), at.x(), at.y());
    if (hit.part == PlotHit::Part::AxisName || hit.part == PlotHit::Part::Axis) {
        axis_menu(hit.axis, event->globalPos());
        return;
    }
    QMenu menu(this);
    QMenu* mapping = menu.addMenu("Mapping");
    for (const Mapping m : {Mapping::MinMax, Mapping::ZeroAligned, Mapping::Common}) {
        QAction* a = mapping->addAction(
            QString::fromUtf8(to_string(m).data(), static_cast<int>(to_string(m).size())));
        a->setCheckable(true);
        a->setChecked(m == mapping_);
        connect(a, &QAction::triggered, this, [this, m] { set_mapping(m); });
    }
    QAction* negate = menu.addAction("Negate brush", this, [this] { negate_current_brush(); });
    QAction* remove = menu.addAction("Delete brush", this, [this] { remove_brush(current_); });
    negate->setEnabled(current_ >= 0);
    remove->setEnabled(current_ >= 0);
    menu.exec(event->globalPos());
}

void ExploreView::axis_menu(std::size_t axis, QPoint global) {
    QMenu menu(this);
    auto edit = [this, axis](auto change) {
        return [this, axis, change] {
            auto axes = axes_;
            change(axes, axis);
            set_axes(std::move(axes));
        };
    };
    menu.addAction("Flip", this,
                   edit([](auto& axes, std::size_t a) { axes[a].flipped = !axes[a].flipped; }));
    menu.addAction("Reset zoom", this, edit([](auto& axes, std::size_t a) {
                       axes[a].scale = 1.0;
                       axes[a].pan = 0.0;
                   }));
    menu.addAction("Duplicate", this, edit([](auto& axes, std::size_t a) {
                       axes.insert(axes.begin() + static_cast<std::ptrdiff_t>(a) + 1, axes[a]);
                   }));
    QAction* remove = menu.addAction("Remove", this, edit([](auto& axes, std::size_t a) {
                                         axes.erase(axes.begin() + static_cast<std::ptrdiff_t>(a));
                                     }));
    remove->setEnabled(axes_.size() > 1);
    QMenu* add = menu.addMenu("Add axis");
    for (std::size_t c = 0; c < table_->column_count(); ++c)
        add->addAction(
            QString::fromStdString(table_->name(c)), this, edit([c](auto& axes, std::size_t a) {
                axes.insert(axes.begin() + static_cast<std::ptrdiff_t>(a) + 1, AxisView{c});
            }));
    menu.exec(global);
}

}  // namespace fovea::instruments::explore
