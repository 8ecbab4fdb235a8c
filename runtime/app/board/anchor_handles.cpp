#include "runtime/app/board/anchor_handles.h"

#include <QImage>
#include <cmath>
#include <string_view>
#include <unordered_set>

#include "instruments/style.h"

namespace fovea::runtime::app::board {

namespace {

constexpr double kHandleRadiusPx = 6.0;
constexpr double kGrabRadiusPx = 10.0;                   // a little more than drawn: easy to catch
constexpr double kSpriteHalfPx = kHandleRadiusPx + 2.0;  // the ring, its pen and antialiasing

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

namespace {

// The ring drawn once at the painter's pixel ratio and stamped at each anchor: stroking
// 500 antialiased rings one by one was most of what edit mode added to a frame of the
// 500-group board (issue #20 item 10). Stamps land on whole device pixels.
const QImage& handle_sprite(qreal dpr, bool filled) {
    static QImage sprites[2];
    QImage& sprite = sprites[filled ? 1 : 0];
    if (!sprite.isNull() && sprite.devicePixelRatio() == dpr) return sprite;
    const int side = static_cast<int>(std::ceil(2.0 * kSpriteHalfPx * dpr));
    sprite = QImage(side, side, QImage::Format_ARGB32_Premultiplied);
    sprite.fill(Qt::transparent);
    sprite.setDevicePixelRatio(dpr);
    QPainter p(&sprite);
    p.setRenderHint(QPainter::Antialiasing);
    const QColor accent = instruments::style::kValue;  // not an alarm colour (ISA-101)
    p.setPen(QPen(accent, 2.0));
    p.setBrush(filled ? QBrush(accent) : Qt::NoBrush);
    p.drawEllipse(QPointF(kSpriteHalfPx, kSpriteHalfPx), kHandleRadiusPx, kHandleRadiusPx);
    return sprite;
}

}  // namespace

void paint_anchor_handles(QPainter& painter, const BoardContent& content,
                          const models::scene::OrbitCamera& camera, glm::vec2 screen,
                          const std::string& dragged) {
    const models::scene::Projector projector(camera, screen);
    const qreal dpr = painter.device() ? painter.device()->devicePixelRatioF() : 1.0;
    std::unordered_set<std::string_view> drawn;
    drawn.reserve(content.groups.size());
    for (const auto& g : content.groups) {
        if (!g.anchor || g.anchor_name.empty() || !drawn.insert(g.anchor_name).second) continue;
        const auto p = projector.project(*g.anchor);
        if (!p.on_screen) continue;
        const QPointF corner(std::round((p.pixel.x - kSpriteHalfPx) * dpr) / dpr,
                             std::round((p.pixel.y - kSpriteHalfPx) * dpr) / dpr);
        painter.drawImage(corner, handle_sprite(dpr, g.anchor_name == dragged));
    }
}

}  // namespace fovea::runtime::app::board
