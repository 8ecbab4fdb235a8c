#pragma once
// Where the rays of each 8x8 pixel block can meet an active brick: every active brick's
// bounding sphere is projected onto the blocks it reaches, and a block's rays sample
// only between the nearest entry and the farthest exit of those spheres (and not at all
// in a block no sphere reaches), instead of walking the inactive bricks in front of and
// behind the visible parts brick by brick. Nothing is lost: a sample outside every
// sphere lies in an inactive brick, which never opens a segment, and a segment open
// where the span ends would be ended there all the same. Per block rather than per
// pixel: splatting every sphere onto its pixels cost more time than it saved
// (measured); 8x8 blocks saved a little more than 16x16. Private to instruments/volume.

#include <vector>

namespace fovea::instruments::volume::detail {

struct Frame;

struct RaySpans {
    static constexpr int kBlock = 8;  // pixels per block side
    // World distances from a ray's start (see render_tile); enter >= exit: no span.
    struct Span {
        float enter, exit;
    };
    int blocks_x = 0;  // blocks per row; numbered row by row
    std::vector<Span> spans;
    const Span& at(int px, int py) const {
        return spans[static_cast<std::size_t>(py / kBlock) * blocks_x +
                     static_cast<std::size_t>(px / kBlock)];
    }
};
RaySpans active_ray_spans(const Frame& f);

}  // namespace fovea::instruments::volume::detail
