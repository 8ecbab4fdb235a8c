#include "instruments/volume/detail/ray_spans.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "instruments/volume/detail/frame.h"

namespace fovea::volume::detail {

std::vector<BrickFootprint> active_brick_footprints(const Frame& f) {
    const RenderVolume& vol = *f.volume;
    const View& v = f.view;
    const glm::ivec3 bd = vol.brick_dims();
    const glm::vec3 box_hi = glm::vec3(vol.dims()) - 0.5f, spacing = vol.spacing();
    // Rounding: a sample the ray walk puts in a brick may lie a hair outside its box.
    const float margin = 1e-3f * std::max({spacing.x, spacing.y, spacing.z});
    std::vector<BrickFootprint> out;
    for (int z = 0; z < bd.z; ++z)
        for (int y = 0; y < bd.y; ++y)
            for (int x = 0; x < bd.x; ++x) {
                const std::size_t b = (static_cast<std::size_t>(z) * bd.y + y) * bd.x + x;
                if (Frame::inactive(f.brick_key[b])) continue;
                // The samples whose nearest voxel lies in the brick, in world units.
                const glm::vec3 lo = glm::vec3(x, y, z) * float(RenderVolume::kBrick) - 0.5f;
                const glm::vec3 hi = glm::min(lo + float(RenderVolume::kBrick), box_hi);
                const glm::vec3 lo_w = (lo + 0.5f) * spacing, hi_w = (hi + 0.5f) * spacing;
                const glm::vec3 d = 0.5f * (lo_w + hi_w) - v.centre;
                const float r = 0.5f * glm::length(hi_w - lo_w) + margin;
                const BrickFootprint fp{glm::dot(d, v.right) / v.pixel_size + 0.5f * v.width - 0.5f,
                                        0.5f * v.height - 0.5f - glm::dot(d, v.up) / v.pixel_size,
                                        glm::dot(d, v.forward) + f.diagonal, r, r / v.pixel_size};
                // Off the image (zoomed in): nothing to splat, and its pixel coordinates
                // could be beyond what an int holds.
                if (fp.px + fp.radius_px < 0.0f || fp.px - fp.radius_px > v.width - 1.0f ||
                    fp.py + fp.radius_px < 0.0f || fp.py - fp.radius_px > v.height - 1.0f)
                    continue;
                out.push_back(fp);
            }
    return out;
}

void splat_footprints(const Frame& f, int y0, int y1, RaySpans& spans) {
    const int w = spans.width;
    const auto first = static_cast<std::size_t>(y0) * w, last = static_cast<std::size_t>(y1) * w;
    std::fill(spans.enter.begin() + first, spans.enter.begin() + last,
              std::numeric_limits<float>::infinity());
    std::fill(spans.exit.begin() + first, spans.exit.begin() + last,
              -std::numeric_limits<float>::infinity());
    const float pixel_size = f.view.pixel_size;
    for (const BrickFootprint& fp : f.footprints) {
        const int r0 = std::max(y0, ceil_int(fp.py - fp.radius_px));
        const int r1 = std::min(y1 - 1, floor_int(fp.py + fp.radius_px));
        for (int py = r0; py <= r1; ++py) {
            // The sphere's chord on this row, and the depth it spans at the row's centre
            // line (the most at any pixel of the row).
            const float dy = static_cast<float>(py) - fp.py;
            const float h2 = fp.radius_px * fp.radius_px - dy * dy;
            if (h2 < 0.0f) continue;
            const float h = std::sqrt(h2);
            const int c0 = std::max(0, ceil_int(fp.px - h));
            const int c1 = std::min(w - 1, floor_int(fp.px + h));
            const float enter = fp.t - h * pixel_size, exit = fp.t + h * pixel_size;
            float* e = &spans.enter[static_cast<std::size_t>(py) * w];
            float* x = &spans.exit[static_cast<std::size_t>(py) * w];
            for (int px = c0; px <= c1; ++px) {
                e[px] = std::min(e[px], enter);
                x[px] = std::max(x[px], exit);
            }
        }
    }
}

}  // namespace fovea::volume::detail
