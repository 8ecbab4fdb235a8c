#pragma once
// A slowly changing part of an instrument's dynamic layer (history marks move once per
// history step), rendered into an image only when its key changes and blitted in
// between. GUI thread only.

#include <cstdint>

#include <QImage>

namespace fovea::instruments::detail {

struct LayerCache {
    QImage image;
    std::uint64_t key = 0;
};

}  // namespace fovea::instruments::detail
