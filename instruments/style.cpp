#include "instruments/style.h"

#include <algorithm>
#include <array>
#include <memory>

namespace fovea::instruments::style {

QColor alarm_color(models::AlarmPriority p) {
    switch (p) {
        case models::AlarmPriority::Critical:
        case models::AlarmPriority::High:
            return {0xe0, 0x32, 0x2b};
        case models::AlarmPriority::Medium:
            return {0xf0, 0x8c, 0x00};
        case models::AlarmPriority::Low:
            return {0xe6, 0xd2, 0x00};
        case models::AlarmPriority::None:
            break;
    }
    return kValue;
}

QColor value_color(models::AlarmPriority p) {
    return p == models::AlarmPriority::None ? kValue : alarm_color(p);
}

QColor source_color(std::size_t index) {
    static const std::array<QColor, 6> colors{{
        {0xd6, 0xd9, 0xdc},  // light grey
        {0x5c, 0xa4, 0xe8},  // blue
        {0x4c, 0xc8, 0xb8},  // cyan-teal
        {0xb0, 0x94, 0xea},  // violet
        {0x8a, 0xb8, 0xf0},  // pale blue
        {0x7c, 0xd8, 0xe8},  // pale cyan
    }};
    return colors[index % colors.size()];
}

const QFont& font(int pixel_size, bool bold) {
    // Two small tables of lazily built fonts: QFont construction resolves the family,
    // which is too slow for every frame.
    static std::array<std::unique_ptr<QFont>, 64> regular, heavy;
    const std::size_t i = static_cast<std::size_t>(std::clamp(pixel_size, 4, 63));
    auto& slot = bold ? heavy[i] : regular[i];
    if (!slot) {
        slot = std::make_unique<QFont>(kFontFamily);
        slot->setPixelSize(static_cast<int>(i));
        slot->setBold(bold);
        slot->setStyleStrategy(
            QFont::StyleStrategy(QFont::NoFontMerging | QFont::NoSubpixelAntialias));
        slot->setHintingPreference(QFont::PreferFullHinting);
    }
    return *slot;
}

const QFontMetricsF& metrics(const QFont& f) {
    static std::array<std::unique_ptr<QFontMetricsF>, 64> regular, heavy;
    const std::size_t i = static_cast<std::size_t>(std::clamp(f.pixelSize(), 4, 63));
    auto& slot = f.bold() ? heavy[i] : regular[i];
    if (!slot) slot = std::make_unique<QFontMetricsF>(font(static_cast<int>(i), f.bold()));
    return *slot;
}

}  // namespace fovea::instruments::style
