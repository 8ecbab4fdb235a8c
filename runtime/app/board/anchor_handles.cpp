#include "runtime/app/board/anchor_handles.h"

#include <cmath>
#include <set>

#include "instruments/style.h"

namespace fovea::runtime::app::board {

namespace {

constexpr double kHandleRadiusPx = 6.0;
constexpr double kGrabRadiusPx = 10.0;  // a little more than drawn: easy to catch

}  // namespace

std::optional<std::string> anchor_at(const BoardContent& content,
                                     const models::scene::OrbitCamera& camera, glm::vec2 screen,
                                     QPointF pos) {
    const models::scene::Projector projector(camera, screen);
    std::optional<std::string> best;
    double best_distance = kGrabRadiusPx;
    for (const auto& g : content.groups) {
        if (!g.anchor || g.anchor_name.empty()) continue;
        const auto p = projector.project(*g.anchor);
        if (!p.on_screen) continue;
        const double d = std::hypot(p.pixel.x - pos.x(), p.pixel.y - pos.y());
        if (d <= best_distance) {
            best_distance = d;
            best = g.anchor_name;
        }
    }
    return best;
}

void paint_anchor_handles(QPainter& painter, const BoardContent& content,
                          const models::scene::OrbitCamera& camera, glm::vec2 screen,
                          const std::string& dragged) {
    const models::scene::Projector projector(camera, screen);
    std::set<std::string> drawn;
    painter.save();
    painter.setRenderHint(QPainter::Antialiasing);
    for (const auto& g : content.groups) {
        if (!g.anchor || g.anchor_name.empty() || !drawn.insert(g.anchor_name).second) continue;
        const auto p = projector.project(*g.anchor);
        if (!p.on_screen) continue;
        const QColor accent = instruments::style::kValue;  // not an alarm colour (ISA-101)
        painter.setPen(QPen(accent, 2.0));
        painter.setBrush(g.anchor_name == dragged ? QBrush(accent) : Qt::NoBrush);
        painter.drawEllipse(QPointF(p.pixel.x, p.pixel.y), kHandleRadiusPx, kHandleRadiusPx);
    }
    painter.restore();
}

}  // namespace fovea::runtime::app::board
