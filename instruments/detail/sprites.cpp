#include "instruments/detail/sprites.h"

#include <cmath>
#include <cstdint>
#include <unordered_map>

#include <QImage>
#include <QPaintDevice>

namespace fovea::instruments::detail {

namespace {

std::uint64_t quantise(double v, double steps) {
    return static_cast<std::uint64_t>(std::lround(v * steps)) & 0xffff;
}

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
    return (h ^ v) * 0x100000001b3ull + (h >> 29);
}

thread_local bool uncached = false;

}  // namespace

bool sprites_uncached() {
    return uncached;
}

UncachedSprites::UncachedSprites(bool active) : previous_(uncached) {
    uncached = uncached || active;
}
UncachedSprites::~UncachedSprites() {
    uncached = previous_;
}

void draw_disc(QPainter& p, QPointF centre, double radius, const QColor& fill,
               const QColor& outline, double outline_width) {
    if (radius <= 0) return;
    const qreal dpr = p.device() ? p.device()->devicePixelRatioF() : 1.0;
    // A transformed painter (a level transition scales) gets the exact ellipse instead,
    // and so does the uncached baseline.
    if (uncached || p.transform().type() > QTransform::TxTranslate) {
        p.save();
        p.setRenderHint(QPainter::Antialiasing, true);
        p.setPen(outline_width > 0 ? QPen(outline, outline_width) : QPen(Qt::NoPen));
        p.setBrush(fill);
        const double r = radius - outline_width / 2;
        p.drawEllipse(centre, r, r);
        p.restore();
        return;
    }
    std::uint64_t key = 0xcbf29ce484222325ull;
    key = mix(key, quantise(radius, 8));
    key = mix(key, fill.rgba());
    key = mix(key, outline.rgba());
    key = mix(key, quantise(outline_width, 8));
    key = mix(key, quantise(dpr, 8));
    static std::unordered_map<std::uint64_t, QImage> cache;
    auto it = cache.find(key);
    if (it == cache.end()) {
        const int side = static_cast<int>(std::ceil(2 * radius * dpr)) + 2;
        QImage img(side, side, QImage::Format_ARGB32_Premultiplied);
        img.fill(Qt::transparent);
        img.setDevicePixelRatio(dpr);
        QPainter ip(&img);
        ip.setRenderHint(QPainter::Antialiasing, true);
        ip.setPen(outline_width > 0 ? QPen(outline, outline_width) : QPen(Qt::NoPen));
        ip.setBrush(fill);
        const double half = side / dpr / 2, r = radius - outline_width / 2;
        ip.drawEllipse(QPointF(half, half), r, r);
        ip.end();
        it = cache.emplace(key, std::move(img)).first;
    }
    const QImage& img = it->second;
    const double half = img.width() / dpr / 2;
    // Whole device pixels: an unscaled blit instead of a resampled one.
    const QPointF at(std::round((centre.x() - half) * dpr) / dpr,
                     std::round((centre.y() - half) * dpr) / dpr);
    p.drawImage(at, img);
}

}  // namespace fovea::instruments::detail
