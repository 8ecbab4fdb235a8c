#pragma once
// The SDOF compositor, an adaptive camera in the sense of thesis section 6.3.3: every
// item arrives as its own layer (premultiplied RGBA, drawn sharp), is blurred by its
// own b with the generalised box filter, and is drawn over the frame, most blurred
// first and sharp items last, so sharp items lie on top and stay bit-identical to
// their layers (section 6.4.2).
//
// Items of equal blur share a pass: layers whose b agree (to 1/16 pixel) and whose
// blurred footprints touch are drawn into one buffer and filtered once, as one image
// plane of a real camera would be, which also saves filtering their margins twice.
// Large blurs take the reduced-resolution path (section 6.6, the "quarter method"):
// above `reduce_above` pixels a buffer is box-downsampled by 2 (by 4 above twice that,
// at most 8), filtered there with the variance that is left, and upsampled
// bilinearly while it is drawn.
//
// Work is split into row bands (rows pass), column strips (columns pass) and frame
// bands (drawing), run on at most `threads` threads of the shared pool
// (models/parallel.h); the cost per pixel does not depend on b.
// Thread contract: one thread calls composite() at a time (the compositor's scratch
// buffers are its own). Layers' pixels must not change, nor overlap the frame, during a
// call. After the first frames no memory is allocated unless the scene grows.

#include <cstdint>
#include <memory>
#include <span>

#include "instruments/sdof/image.h"

namespace fovea::instruments::sdof {

struct CompositorConfig {
    int threads = 2;             // at most, including the calling thread; at least 1
    int passes = 3;              // box passes: 1 box, 2 triangle, 3 close to a Gaussian
    float reduce_above = 10.0f;  // blur diameters above this use the reduced path; 0: never
};

struct Layer {
    ConstRgbaView pixels;  // premultiplied RGBA, the item drawn sharp
    int x = 0;             // frame position of the layer's top-left pixel
    int y = 0;
    float blur = 0.0f;  // b, blur diameter in frame pixels; b <= 1 (or NaN) is sharp,
                        // more than 256 is taken as 256
};

struct CompositeStats {
    std::uint32_t sharp = 0;            // layers drawn unfiltered
    std::uint32_t blurred = 0;          // layers drawn blurred
    std::uint32_t buffers = 0;          // buffers filtered: fewer than `blurred` when layers share
    std::uint32_t reduced = 0;          // buffers filtered at reduced resolution
    std::uint32_t outside = 0;          // layers that cannot touch the frame (not drawn)
    std::uint32_t empty = 0;            // layers without pixels
    std::uint64_t pixels_filtered = 0;  // buffer pixels that went through the filter
};

namespace detail {
class CompositorImpl;
}

class Compositor {
  public:
    explicit Compositor(const CompositorConfig& config = {});
    ~Compositor();
    Compositor(const Compositor&) = delete;
    Compositor& operator=(const Compositor&) = delete;

    // Draws `layers` over `frame` (which holds the background). Layers with equal blur
    // are drawn in the order given; the result does not depend on the thread count.
    CompositeStats composite(std::span<const Layer> layers, RgbaView frame);

    const CompositorConfig& config() const;

  private:
    std::unique_ptr<detail::CompositorImpl> impl_;
};

}  // namespace fovea::instruments::sdof
