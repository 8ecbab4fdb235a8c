#pragma once
// The inner loops of the box filter, shared by box_filter.cpp and the compositor.
// Passes run on 16-bit samples with fractional bits, so rounding happens once per
// direction rather than once per pass (8-bit intermediates lose the faint tails of
// wide blurs). Two formats:
//  - narrow kernels (at most 15 inner taps, every blur the compositor does at full
//    resolution up to b = 26): samples 8.4, the running sum fits 16 bits, and
//    out = hi16(S * inner) + hi16(E * edge) + 1, all in 16-bit lanes (the +1, left
//    out where S and E are 0, makes up for the two truncations on average);
//  - wide kernels: samples 8.8, a 32-bit running sum and
//    out = (S * inner + E * edge + 2^15) >> 16.
// S is the running sum of the 2k + 1 inner taps, E the sum of the two edge taps; both
// weights are rounded down, so a constant 255 never overflows.
// Any thread; every function works on caller-owned memory only.

#include <cstdint>
#include <vector>

#include "instruments/sdof/box_filter.h"

namespace fovea::instruments::sdof::detail {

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
    bool narrow = true;  // radius <= kNarrowRadius: 8.4 samples, 16-bit sums
    // The same weights as 16-bit values (n > 1, so they fit); kept as such because GCC
    // turns a 16 x 16 multiply-high into one vector instruction only when it sees
    // 16-bit operands.
    std::uint16_t inner16 = 0;
    std::uint16_t edge16 = 0;
    int shift() const { return narrow ? 4 : 8; }  // fractional bits of the samples
};
inline constexpr int kNarrowRadius = 7;
FixedKernel fixed(const BoxKernel& k);

// One pass down a strip of `steps` steps of kStripLanes samples. `in` must be
// readable from step -(radius + 1) to steps + radius, zero outside [0, steps).
void box_pass_strip(const std::uint16_t* in, std::uint16_t* out, int steps, const FixedKernel& k);

// Per-thread buffers with zero guards; grow as needed, never shrink.
class LineScratch {
  public:
    // Filters the columns [0, width) (width <= kStripPixels) of `rows` rows starting at
    // `top`, `stride` bytes apart, in place, with `passes` passes.
    void blur_strip(std::uint8_t* top, std::ptrdiff_t stride, int rows, int width,
                    const FixedKernel& k, int passes);
    // Filters `rows` rows (rows <= kStripPixels) of `width` pixels starting at `top`
    // along x, in place: the band is transposed into a strip.
    void blur_band(std::uint8_t* top, std::ptrdiff_t stride, int rows, int width,
                   const FixedKernel& k, int passes);

  private:
    // Two guarded strips of `steps` steps, guards zeroed; returns step 0 of the first.
    std::uint16_t* prepare(int steps, int guard);
    // Runs the passes from strip a; returns the strip holding the result.
    const std::uint16_t* run(std::uint16_t* a, int steps, const FixedKernel& k, int passes);
    std::vector<std::uint16_t> buffer_;
    std::size_t half_ = 0;                // offset of the second strip, in samples
    std::vector<std::uint8_t> zero_row_;  // stands in for rows past a short band
    std::vector<std::uint8_t> bytes_;     // a band transposed, 8 bits per channel
};

}  // namespace fovea::instruments::sdof::detail
