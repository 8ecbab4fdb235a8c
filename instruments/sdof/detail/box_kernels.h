#pragma once
// The inner loops of the box filter, shared by box_filter.cpp and the compositor.
// Fixed point: out = (S * inner + E * edge + 2^15) >> 16, where S is the running sum
// of the 2k + 1 inner taps and E the sum of the two edge taps. Weights are rounded
// down so a constant 255 never overflows (at most 0.05 % darker for k < 16).
// Any thread; every function works on caller-owned memory only.

#include <cstdint>
#include <vector>

#include "instruments/sdof/box_filter.h"

namespace fovea::sdof::detail {

// Columns are filtered in strips of 16 pixels (one 64-byte cache line per row), so
// the inner loop runs over 64 independent lanes and vectorises.
inline constexpr int kStripPixels = 16;
inline constexpr int kStripBytes = 4 * kStripPixels;

struct FixedKernel {
    int radius = 0;
    std::uint32_t inner = 65536;  // 2^16 / n, rounded down
    std::uint32_t edge = 0;       // 2^16 * a / n, rounded down
    bool identity = true;
};
FixedKernel fixed(const BoxKernel& k);

// One pass along `count` pixels 4 bytes apart. `in` must be readable from pixel
// -(radius + 1) to count + radius, transparent outside [0, count).
void box_pass_line(const std::uint8_t* in, std::uint8_t* out, int count, const FixedKernel& k);
// One pass down a strip of `rows` rows kStripBytes apart, same padding rule in rows.
void box_pass_strip(const std::uint8_t* in, std::uint8_t* out, int rows, const FixedKernel& k);

// Per-thread buffers with transparent guards; grow as needed, never shrink.
class LineScratch {
public:
    // Filters one row of `width` pixels in place with `passes` passes.
    void blur_row(std::uint8_t* row, int width, const FixedKernel& k, int passes);
    // Filters `rows` rows (rows <= kStripPixels) starting at `top`, `stride` bytes
    // apart, along x: the band is transposed into a strip so that the strip loop, which
    // vectorises, runs along the rows; about twice as fast as blur_row row by row.
    void blur_band(std::uint8_t* top, std::ptrdiff_t stride, int rows, int width, const FixedKernel& k,
                   int passes);
    // Filters the columns [0, width) (width <= kStripPixels) of `rows` rows starting at
    // `top`, `stride` bytes apart, in place.
    void blur_strip(std::uint8_t* top, std::ptrdiff_t stride, int rows, int width, const FixedKernel& k,
                    int passes);

private:
    // Two guarded buffers of `count` items of `item_bytes`, guards zeroed.
    std::uint8_t* prepare(int count, int item_bytes, int guard);
    std::vector<std::uint8_t> buffer_;
    std::size_t half_ = 0;  // offset of the second buffer
};

}  // namespace fovea::sdof::detail
