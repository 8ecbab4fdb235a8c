#pragma once
// Row operations of the compositor on premultiplied RGBA8: Porter-Duff "over" and the
// resampling of the reduced-resolution path. Any thread; caller-owned memory only.

#include <cstdint>

namespace fovea::instruments::sdof::detail {

// dst = src + dst * (1 - src alpha), exactly rounded; an opaque source pixel replaces
// the destination bit for bit, a transparent one leaves it untouched.
void over_row(std::uint8_t* dst, const std::uint8_t* src, int count);

// One row of a box-downsampled image: pixel u is the mean of the factor x factor block
// at (u * factor, 0) of `rows` (rows 0..factor-1 of the source, `stride` apart, each
// `width` pixels; pixels past `width` count as transparent). Writes ceil(width/factor).
void downsample_row(const std::uint8_t* rows, std::ptrdiff_t stride, int width, int factor,
                    std::uint8_t* out);

// Bilinear upsampling by `factor` with pixel centres aligned (a full-resolution pixel
// at x samples the low-resolution row at (x + 0.5) / factor - 0.5). The weight of the
// two samples for a full-resolution coordinate x = q * factor + phase: low-resolution
// q + offset and the one after it, the second weighing `weight` / 256.
struct UpsampleTap {
    int offset = 0;  // -1 or 0
    int weight = 0;
};
UpsampleTap upsample_tap(int phase, int factor);
// Vertical step for a strip: out = low row a * (256 - w) + row b * w, rounded.
void lerp_row(const std::uint8_t* a, const std::uint8_t* b, int weight, int bytes,
              std::uint8_t* out);
// Horizontal step: `count` full-resolution pixels starting at full-resolution x0 from
// the low-resolution row `low` of `low_width` pixels (clamped at its ends).
void upsample_row(const std::uint8_t* low, int low_width, int factor, int x0, int count,
                  std::uint8_t* out);

}  // namespace fovea::instruments::sdof::detail
