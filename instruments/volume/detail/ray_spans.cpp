#include "instruments/volume/detail/ray_spans.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "instruments/volume/detail/frame.h"

namespace fovea::instruments::volume::detail {

RaySpans active_ray_spans(const Frame& f) {
    const RenderVolume& vol = *f.volume;
    const View& v = f.view;
    constexpr int block = RaySpans::kBlock;
    RaySpans out;
    out.blocks_x = (v.width + block - 1) / block;
    const int blocks_y = (v.height + block - 1) / block;
    const float none = std::numeric_limits<float>::infinity();
    out.spans.assign(static_cast<std::size_t>(out.blocks_x) * blocks_y, {none, -none});
    const glm::ivec3 bd = vol.brick_dims();
    const glm::vec3 spacing = vol.spacing();
    // Rounding: a sample the ray walk puts in a brick may lie a hair outside its box.
    const float margin = 1e-3f * std::max({spacing.x, spacing.y, spacing.z});
    const float ps = v.pixel_size;
    for (int z = 0; z < bd.z; ++z)
        for (int y = 0; y < bd.y; ++y)
            for (int x = 0; x < bd.x; ++x) {
                const std::size_t b = (static_cast<std::size_t>(z) * bd.y + y) * bd.x + x;
                if (Frame::inactive(f.brick_key[b])) continue;
                // The brick's samples, in world units.
                const auto [lo, hi] = brick_sample_box({x, y, z}, vol.dims());
                const glm::vec3 lo_w = (lo + 0.5f) * spacing, hi_w = (hi + 0.5f) * spacing;
                const glm::vec3 d = 0.5f * (lo_w + hi_w) - v.centre;
                const float r = 0.5f * glm::length(hi_w - lo_w) + margin;
                // The centre in pixel coordinates (pixel (px, py) has its centre there),
                // its depth along the rays, and the radius in pixels.
                const float cx = glm::dot(d, v.right) / ps + 0.5f * v.width - 0.5f;
                const float cy = 0.5f * v.height - 0.5f - glm::dot(d, v.up) / ps;
                const float t = glm::dot(d, v.forward) + f.diagonal, r_px = r / ps;
                // Off the image (zoomed in): nothing to do, and its pixel coordinates
                // could be beyond what an int holds.
                if (cx + r_px < 0.0f || cx - r_px > v.width - 1.0f || cy + r_px < 0.0f ||
                    cy - r_px > v.height - 1.0f)
                    continue;
                const int bx0 = std::max(0, floor_int((cx - r_px) / block)),
                          bx1 = std::min(out.blocks_x - 1, floor_int((cx + r_px) / block)),
                          by0 = std::max(0, floor_int((cy - r_px) / block)),
                          by1 = std::min(blocks_y - 1, floor_int((cy + r_px) / block));
                for (int by = by0; by <= by1; ++by)
                    for (int bx = bx0; bx <= bx1; ++bx) {
                        // The block's pixel centre nearest to the sphere's: the sphere is
                        // at most sqrt(r^2 - dist^2) deep there, and no deeper elsewhere.
                        const float nx =
                            std::clamp(cx, float(bx * block),
                                       float(std::min(bx * block + block, v.width) - 1));
                        const float ny =
                            std::clamp(cy, float(by * block),
                                       float(std::min(by * block + block, v.height) - 1));
                        const float h2 =
                            r_px * r_px - (nx - cx) * (nx - cx) - (ny - cy) * (ny - cy);
                        if (h2 < 0.0f) continue;
                        const float h = std::sqrt(h2) * ps;
                        RaySpans::Span& s =
                            out.spans[static_cast<std::size_t>(by) * out.blocks_x + bx];
                        s.enter = std::min(s.enter, t - h);
                        s.exit = std::max(s.exit, t + h);
                    }
            }
    return out;
}

}  // namespace fovea::instruments::volume::detail
