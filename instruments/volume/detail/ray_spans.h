#pragma once
// Where each pixel's ray can meet an active brick: every active brick's bounding sphere
// splatted onto the image. A ray outside all spheres is not cast, and the others start
// at the first sphere they enter and stop after the last they leave, instead of walking
// the inactive bricks in front of and behind the visible parts brick by brick (in the
// shaded DVR bench they were half of all brick visits). Nothing is lost: a sample
// outside every sphere lies in an inactive brick, which never opens a segment, and a
// segment open at the end of the span would be ended there all the same. Private to
// instruments/volume.

#include <vector>

namespace fovea::volume::detail {

struct Frame;

// One active brick as seen from the camera: its centre on the image (pixel
// coordinates, pixel (px, py) has its centre at (px, py)), its depth along the rays
// and its bounding radius (world units).
struct BrickFootprint {
    float px, py, t, radius_world, radius_px;
};
std::vector<BrickFootprint> active_brick_footprints(const Frame& f);

// Per pixel, the world distances from the ray's start (see render_tile) between which
// its ray may meet an active brick; enter >= exit: it meets none.
struct RaySpans {
    int width = 0;
    std::vector<float> enter, exit;
};
// Fills rows [y0, y1) of `spans` (already sized) from the frame's footprints; calls on
// disjoint rows may run at once.
void splat_footprints(const Frame& f, int y0, int y1, RaySpans& spans);

}  // namespace fovea::volume::detail
