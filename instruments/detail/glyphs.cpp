#include "instruments/detail/glyphs.h"

#include <array>
#include <cmath>
#include <memory>
#include <unordered_map>

#include <QImage>
#include <QPaintDevice>

#include "instruments/detail/painters.h"
#include "instruments/detail/sprites.h"
#include "instruments/style.h"

namespace fovea::instruments::detail {

namespace {

constexpr double kPad = 2.0;  // logical pixels around each glyph for antialiasing

constexpr char16_t kEllipsis = 0x2026;

struct Atlas {
    std::unordered_map<char16_t, std::pair<QImage, double>> glyphs;  // image, advance
    double ascent = 0, height = 0;
    QFont font;
    QColor color;
    qreal dpr = 1;

    const std::pair<QImage, double>& get(char16_t ch) {
        auto it = glyphs.find(ch);
        if (it != glyphs.end()) return it->second;
        const double advance = style::metrics(font).horizontalAdvance(QChar(ch));
        QImage img(static_cast<int>(std::ceil((advance + 2 * kPad) * dpr)),
                   static_cast<int>(std::ceil(height * dpr)), QImage::Format_ARGB32_Premultiplied);
        img.setDevicePixelRatio(dpr);
        img.fill(Qt::transparent);
        QPainter p(&img);
        p.setRenderHint(QPainter::TextAntialiasing, true);
        p.setFont(font);
        p.setPen(color);
        p.drawText(QPointF(kPad, ascent + kPad / 2), QString(QChar(ch)));
        p.end();
        return glyphs.emplace(ch, std::pair{std::move(img), advance}).first->second;
    }
};

Atlas& atlas_for(const QFont& font, const QColor& c, qreal dpr) {
    static std::unordered_map<std::uint64_t, std::unique_ptr<Atlas>> atlases;
    const std::uint64_t key = static_cast<std::uint64_t>(font.pixelSize()) |
                              static_cast<std::uint64_t>(font.bold()) << 8 |
                              static_cast<std::uint64_t>(std::lround(dpr * 8)) << 9 |
                              static_cast<std::uint64_t>(c.rgba()) << 24;
    auto& slot = atlases[key];
    if (!slot) {
        slot = std::make_unique<Atlas>();
        const QFontMetricsF& m = style::metrics(font);
        slot->ascent = m.ascent();
        slot->height = m.ascent() + m.descent() + kPad;
        slot->font = font;
        slot->color = c;
        slot->dpr = dpr;
    }
    return *slot;
}

bool latin1(const QString& text) {
    for (QChar ch : text)
        if (ch.unicode() > 0xff) return false;
    return true;
}

}  // namespace

double readout_width(const QString& text, const QFont& font) {
    const QFontMetricsF& m = style::metrics(font);
    double w = 0;
    for (QChar ch : text) w += m.horizontalAdvance(ch);
    return w;
}

void draw_readout(QPainter& p, const QRectF& box, int flags, const QString& text, const QFont& font,
                  const QColor& c) {
    const qreal dpr = p.device() ? p.device()->devicePixelRatioF() : 1.0;
    if (sprites_uncached() || p.transform().type() > QTransform::TxTranslate || !latin1(text)) {
        draw_text(p, box, flags, text, font, c);
        return;
    }
    Atlas& a = atlas_for(font, c, dpr);
    // Measure with the atlas' advances; too wide: as many characters as fit, then "…".
    double w = 0;
    int shown = 0;
    for (QChar ch : text) w += a.get(ch.unicode()).second;
    shown = static_cast<int>(text.size());
    bool ellipsis = false;
    if (w > box.width() + 0.5) {
        const double room = box.width() - a.get(kEllipsis).second;
        w = 0;
        shown = 0;
        for (QChar ch : text) {
            const double next = a.get(ch.unicode()).second;
            if (w + next > room) break;
            w += next;
            ++shown;
        }
        w += a.get(kEllipsis).second;
        ellipsis = true;
    }
    const QFontMetricsF& m = style::metrics(font);
    double x = box.left();
    if (flags & Qt::AlignRight)
        x = box.right() - w;
    else if (flags & Qt::AlignHCenter)
        x = box.center().x() - w / 2;
    double baseline = box.top() + m.ascent();
    if (flags & Qt::AlignBottom)
        baseline = box.bottom() - m.descent();
    else if (flags & Qt::AlignVCenter)
        baseline = box.center().y() + (m.ascent() - m.descent()) / 2;
    // Glyphs on whole device pixels, as hinted text is.
    const double top = std::round((baseline - a.ascent - kPad / 2) * dpr) / dpr;
    auto put = [&](char16_t ch) {
        const auto& g = a.get(ch);
        if (ch != u' ') p.drawImage(QPointF(std::round((x - kPad) * dpr) / dpr, top), g.first);
        x += g.second;
    };
    for (int i = 0; i < shown; ++i) put(text[i].unicode());
    if (ellipsis) put(kEllipsis);
}

}  // namespace fovea::instruments::detail
