#include "instruments/sdof/detail/pixel_ops.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "instruments/sdof/detail/simd.h"

// Pixels are handled as 32-bit words, two channels at a time in 16-bit halves
// (red and blue, green and alpha): products of an 8-bit channel and an 8-bit weight
// fit in a half, so one multiply serves two channels and the loops vectorise.
namespace fovea::instruments::sdof::detail {

static_assert(std::endian::native == std::endian::little,
              "pixel words assume R, G, B, A from the low byte");

namespace {
constexpr std::uint32_t kLow = 0x00FF00FFu;

inline std::uint32_t load(const std::uint8_t* p) {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
}
inline void store(std::uint8_t* p, std::uint32_t v) {
    std::memcpy(p, &v, 4);
}

// Both halves of x divided by 255, rounded to nearest (exact for halves <= 255 * 255).
inline std::uint32_t div255_pairs(std::uint32_t x) {
    x += 0x00800080u;
    return ((x + ((x >> 8) & kLow)) >> 8) & kLow;
}
}  // namespace

FOVEA_SDOF_CLONES
void over_row(std::uint8_t* dst, const std::uint8_t* src, int count) {
    for (int i = 0; i < count; ++i) {
        const std::uint32_t s = load(src + 4 * i), d = load(dst + 4 * i);
        const std::uint32_t keep = 255u - (s >> 24);  // alpha is the fourth byte (little endian)
        const std::uint32_t rb = div255_pairs((d & kLow) * keep);
        const std::uint32_t ga = div255_pairs(((d >> 8) & kLow) * keep);
        store(dst + 4 * i, s + (rb | (ga << 8)));
    }
}

namespace {
// The common case, written so that it vectorises: 2 x 2 blocks, no partial block.
FOVEA_SDOF_CLONES
void downsample_pairs(const std::uint8_t* r0, const std::uint8_t* r1, int low_width,
                      std::uint8_t* out) {
    for (int u = 0; u < low_width; ++u) {
        const std::uint32_t a = load(r0 + 8 * u), b = load(r0 + 8 * u + 4);
        const std::uint32_t c = load(r1 + 8 * u), d = load(r1 + 8 * u + 4);
        const std::uint32_t rb = (a & kLow) + (b & kLow) + (c & kLow) + (d & kLow) + 0x00020002u;
        const std::uint32_t ga = ((a >> 8) & kLow) + ((b >> 8) & kLow) + ((c >> 8) & kLow) +
                                 ((d >> 8) & kLow) + 0x00020002u;
        store(out + 4 * u, ((rb >> 2) & kLow) | (((ga >> 2) & kLow) << 8));
    }
}
}  // namespace

void downsample_row(const std::uint8_t* rows, std::ptrdiff_t stride, int width, int factor,
                    std::uint8_t* out) {
    int u = 0;
    if (factor == 2) {
        u = width / 2;
        downsample_pairs(rows, rows + stride, u, out);
    }
    const int shift = factor == 1 ? 0 : factor == 2 ? 2 : factor == 4 ? 4 : 6;
    const std::uint32_t half = ((1u << shift) >> 1) * 0x00010001u;
    const int low_width = (width + factor - 1) / factor;
    for (; u < low_width; ++u) {
        // At most 64 channel values of 255 per half: 16,320 fits.
        std::uint32_t rb = 0, ga = 0;
        const int x_end = std::min(width, (u + 1) * factor);
        for (int dy = 0; dy < factor; ++dy) {
            const std::uint8_t* row = rows + dy * stride;
            for (int x = u * factor; x < x_end; ++x) {
                const std::uint32_t p = load(row + 4 * x);
                rb += p & kLow;
                ga += (p >> 8) & kLow;
            }
        }
        store(out + 4 * u,
              (((rb + half) >> shift) & kLow) | ((((ga + half) >> shift) & kLow) << 8));
    }
}

UpsampleTap upsample_tap(int phase, int factor) {
    const double t = (phase + 0.5) / factor - 0.5;  // in (-0.5, 0.5)
    const double phi = t < 0.0 ? t + 1.0 : t;
    return {t < 0.0 ? -1 : 0, static_cast<int>(std::lround(phi * 256.0))};
}

FOVEA_SDOF_CLONES
void lerp_row(const std::uint8_t* a, const std::uint8_t* b, int weight, int bytes,
              std::uint8_t* out) {
    const std::uint32_t wb = static_cast<std::uint32_t>(weight), wa = 256u - wb;
    for (int i = 0; i < bytes; ++i)
        out[i] = static_cast<std::uint8_t>((a[i] * wa + b[i] * wb + 128u) >> 8);
}

namespace {
inline std::uint32_t lerp_pixel(std::uint32_t a, std::uint32_t b, std::uint32_t wb) {
    const std::uint32_t wa = 256u - wb;
    const std::uint32_t rb = (((a & kLow) * wa + (b & kLow) * wb + 0x00800080u) >> 8) & kLow;
    const std::uint32_t ga =
        ((((a >> 8) & kLow) * wa + ((b >> 8) & kLow) * wb + 0x00800080u) >> 8) & kLow;
    return rb | (ga << 8);
}
}  // namespace

namespace {
// Factor 2 away from the ends: full-resolution pixels 2q and 2q + 1 lie a quarter of a
// low pixel before and after low pixel q.
FOVEA_SDOF_CLONES
void upsample_pairs(const std::uint8_t* low, int q_begin, int q_end, std::uint8_t* out) {
    for (int q = q_begin; q < q_end; ++q) {
        const std::uint32_t before = load(low + 4 * (q - 1)), here = load(low + 4 * q),
                            after = load(low + 4 * (q + 1));
        store(out + 8 * (q - q_begin), lerp_pixel(before, here, 192));
        store(out + 8 * (q - q_begin) + 4, lerp_pixel(here, after, 64));
    }
}
}  // namespace

void upsample_row(const std::uint8_t* low, int low_width, int factor, int x0, int count,
                  std::uint8_t* out) {
    UpsampleTap taps[8];
    for (int p = 0; p < factor; ++p) taps[p] = upsample_tap(p, factor);
    const int last = low_width - 1;
    int q = x0 / factor, p = x0 % factor;
    for (int i = 0; i < count;) {
        if (factor == 2 && p == 0 && q >= 1) {
            // The clamp-free middle, two pixels per low pixel.
            const int q_end = std::min(last, q + (count - i) / 2);
            if (q_end > q) {
                upsample_pairs(low, q, q_end, out + 4 * i);
                i += 2 * (q_end - q);
                q = q_end;
                continue;
            }
        }
        const UpsampleTap t = taps[p];
        const int u = q + t.offset;
        const std::uint32_t a = load(low + 4 * std::clamp(u, 0, last));
        const std::uint32_t b = load(low + 4 * std::clamp(u + 1, 0, last));
        store(out + 4 * i, lerp_pixel(a, b, static_cast<std::uint32_t>(t.weight)));
        ++i;
        if (++p == factor) p = 0, ++q;
    }
}

}  // namespace fovea::instruments::sdof::detail
