#pragma once
// Views of a QImage's pixels for the Qt-free core, without a copy. The image must be
// Format_RGBA8888_Premultiplied (byte order R, G, B, A, as image.h expects).

#include <cassert>

#include <QImage>

#include "instruments/sdof/image.h"

namespace fovea::instruments::sdof::detail {

inline RgbaView view(QImage& image) {
    assert(image.format() == QImage::Format_RGBA8888_Premultiplied);
    return {image.bits(), image.width(), image.height(), image.bytesPerLine()};
}

inline ConstRgbaView const_view(const QImage& image) {
    assert(image.format() == QImage::Format_RGBA8888_Premultiplied);
    return {image.constBits(), image.width(), image.height(), image.bytesPerLine()};
}

}  // namespace fovea::instruments::sdof::detail
