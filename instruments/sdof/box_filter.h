#pragma once
// The generalised box filter of SDOF (thesis section 6.6, Fig. 6.6 right): a box of
// any real size n >= 1, not only odd integers. Its 2k + 1 inner taps weigh 1 and its
// two edge taps, k + 1 pixels out, weigh the fractional remainder a = (n - 2k - 1) / 2,
// all divided by n. Between two integer sizes the kernel is a convex combination of
// theirs, so blur changes smoothly as b is animated. A running sum makes every pass
// cost the same per pixel whatever n is; repeated passes approach a Gaussian (one: box,
// two: triangle, three: piecewise quadratic). The filter is separable: rows, then
// columns. Pixels outside an image count as transparent, so a layer that is to be
// blurred needs a transparent margin of reach() pixels.
// Free functions on caller-owned buffers: any thread.

#include "instruments/sdof/image.h"

namespace fovea::instruments::sdof {

struct BoxKernel {
    int radius = 0;     // k: taps -k..k weigh 1
    float edge = 0.0f;  // a in [0, 1): the taps at -(k + 1) and k + 1

    // n = 2k + 1 + 2a; sizes below 1 give the identity (k = 0, a = 0).
    static BoxKernel of_size(float n);
    float size() const { return 2.0f * radius + 1.0f + 2.0f * edge; }
    bool identity() const { return radius == 0 && edge <= 0.0f; }
    // How far one pass spreads a pixel.
    int reach() const { return edge > 0.0f ? radius + 1 : radius; }
    // Of the normalised kernel, in pixels squared.
    double variance() const;
};

// Fovea's blur b is the size of the single box whose spread the result has: the
// kernel of each of `passes` passes is chosen so that the passes together have the
// variance of BoxKernel::of_size(b). So b means the same width whatever the number of
// passes, and b = 1 is sharp.
BoxKernel pass_kernel(float b, int passes);
// The same for a total variance in pixels squared (0: identity).
BoxKernel pass_kernel_for_variance(double variance, int passes);

// One or more passes along every row (or column) of `image`, in place.
void blur_rows(RgbaView image, const BoxKernel& kernel, int passes);
void blur_columns(RgbaView image, const BoxKernel& kernel, int passes);
// Rows then columns, with pass_kernel(b, passes). One thread; for many items or
// large images use the Compositor.
void blur(RgbaView image, float b, int passes = 3);

}  // namespace fovea::instruments::sdof
