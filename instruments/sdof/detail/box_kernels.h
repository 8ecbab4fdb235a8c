#pragma once
// The inner loops of the box filter, shared by box_filter.cpp and the compositor.
// Passes run on 16-bit samples with 8 fractional bits, so rounding happens once per
// direction rather than once per pass (8-bit intermediates lose the faint tails of
// wide blurs). Fixed point: out = (S * inner + E * edge + 2^15) >> 16, where S is the
// running sum of the 2k + 1 inner taps and E the sum of the two edge taps; both
// weights are rounded down, so a constant 255 never overflows 32 bits or 8 bits (at
// most 0.05 % darker for k < 16).
// Any thread; every function works on caller-owned memory only.

#include <cstdint>
#include <vector>

#include "instruments/sdof/box_filter.h"

namespace fovea::sdof::detail {

// Filtering runs in strips of 16 pixels (64 channel lanes per step), so the inner
// loop runs over independent lanes and vectorises. Columns are strips directly; rows
// are transposed into strips, 16 rows at a time.
inline constexpr int kStripPixels = 16;
inline constexpr int kStripLanes = 4 * kStripPixels;

struct FixedKernel {
    int radius = 0;
    std::uint32_t inner = 65536;  // 2^16 / n, rounded down
    std::uint32_t edge = 0;       // 2^16 * a / n, rounded down
    bool identity = true;
};
FixedKernel fixed(const BoxKernel& k);

// One pass down a strip of `steps` steps of kStripLanes samples. `in` must be
// readable from step -(radius + 1) to steps + radius, zero outside [0, steps).
void box_pass_strip(const std::uint16_t* in, std::uint16_t* out, int steps, const FixedKernel& k);

// Per-thread buffers with zero guards; grow as needed, never shrink.
class LineScratch {
public:
    // Filters the columns [0, width) (width <= kStripPixels) of `rows` rows starting at
    // `top`, `stride` bytes apart, in place, with `passes` passes.
    void blur_strip(std::uint8_t* top, std::ptrdiff_t stride, int rows, int width, const FixedKernel& k,
                    int passes);
    // Filters `rows` rows (rows <= kStripPixels) of `width` pixels starting at `top`
    // along x, in place: the band is transposed into a strip.
    void blur_band(std::uint8_t* top, std::ptrdiff_t stride, int rows, int width, const FixedKernel& k,
                   int passes);

private:
    // Two guarded strips of `steps` steps, guards zeroed; returns step 0 of the first.
    std::uint16_t* prepare(int steps, int guard);
    // Runs the passes from strip a; returns the strip holding the result.
    const std::uint16_t* run(std::uint16_t* a, int steps, const FixedKernel& k, int passes);
    std::vector<std::uint16_t> buffer_;
    std::size_t half_ = 0;  // offset of the second strip, in samples
};

}  // namespace fovea::sdof::detail
