#include "instruments/sdof/detail/box_kernels.h"

#include <cmath>
#include <cstring>

#include "instruments/sdof/detail/simd.h"

namespace fovea::sdof::detail {

FixedKernel fixed(const BoxKernel& k) {
    FixedKernel f;
    f.radius = k.radius;
    f.identity = k.identity();
    if (f.identity) return f;
    const double n = k.size();
    f.inner = static_cast<std::uint32_t>(std::floor(65536.0 / n));
    f.edge = static_cast<std::uint32_t>(std::floor(65536.0 * k.edge / n));
    return f;
}

FOVEA_SDOF_CLONES
void box_pass_strip(const std::uint16_t* __restrict in, std::uint16_t* __restrict out, int steps,
                    const FixedKernel& k) {
    const int r = k.radius;
    const std::uint32_t inner = k.inner, edge = k.edge;
    // Samples are at most 255 * 256, weights sum to at most 2^16: 32 bits suffice.
    std::uint32_t s[kStripLanes] = {};
    for (int i = -r; i <= r; ++i)
        for (int j = 0; j < kStripLanes; ++j) s[j] += in[i * kStripLanes + j];
    const std::uint16_t* lead = in + (r + 1) * kStripLanes;    // enters the window after this step
    const std::uint16_t* trail = in - r * kStripLanes;         // leaves it
    const std::uint16_t* behind = in - (r + 1) * kStripLanes;  // the edge tap on the other side
    for (int y = 0; y < steps; ++y) {
        for (int j = 0; j < kStripLanes; ++j) {
            const std::uint32_t e = std::uint32_t{behind[j]} + lead[j];
            out[j] = static_cast<std::uint16_t>((s[j] * inner + e * edge + 0x8000u) >> 16);
            s[j] += std::uint32_t{lead[j]} - trail[j];
        }
        lead += kStripLanes, trail += kStripLanes, behind += kStripLanes, out += kStripLanes;
    }
}

namespace {
// 8-bit channels to 8.8 samples and back (rounded).
FOVEA_SDOF_CLONES
void widen(const std::uint8_t* src, std::uint16_t* dst, int channels) {
    for (int i = 0; i < channels; ++i) dst[i] = static_cast<std::uint16_t>(src[i] << 8);
}
FOVEA_SDOF_CLONES
void narrow(const std::uint16_t* src, std::uint8_t* dst, int channels) {
    for (int i = 0; i < channels; ++i) dst[i] = static_cast<std::uint8_t>((src[i] + 128u) >> 8);
}
}  // namespace

std::uint16_t* LineScratch::prepare(int steps, int guard) {
    const std::size_t guard_samples = static_cast<std::size_t>(guard) * kStripLanes;
    const std::size_t body = static_cast<std::size_t>(steps) * kStripLanes;
    half_ = body + 2 * guard_samples;
    if (buffer_.size() < 2 * half_) buffer_.resize(2 * half_);
    std::uint16_t* a = buffer_.data();
    for (std::uint16_t* base : {a, a + half_}) {
        std::memset(base, 0, guard_samples * 2);
        std::memset(base + guard_samples + body, 0, guard_samples * 2);
    }
    return a + guard_samples;
}

const std::uint16_t* LineScratch::run(std::uint16_t* a, int steps, const FixedKernel& k, int passes) {
    std::uint16_t* b = a + half_;
    std::uint16_t* src = a;
    for (int p = 0; p < passes; ++p) {
        std::uint16_t* dst = src == a ? b : a;
        box_pass_strip(src, dst, steps, k);
        src = dst;
    }
    return src;
}

void LineScratch::blur_strip(std::uint8_t* top, std::ptrdiff_t stride, int rows, int width, const FixedKernel& k,
                             int passes) {
    if (k.identity || passes <= 0 || rows <= 0 || width <= 0) return;
    std::uint16_t* a = prepare(rows, k.radius + 1);
    const int used = 4 * width;
    for (int y = 0; y < rows; ++y) {
        std::uint16_t* step = a + y * kStripLanes;
        widen(top + y * stride, step, used);
        if (used < kStripLanes) std::memset(step + used, 0, (kStripLanes - used) * 2);
    }
    const std::uint16_t* result = run(a, rows, k, passes);
    for (int y = 0; y < rows; ++y) narrow(result + y * kStripLanes, top + y * stride, used);
}

void LineScratch::blur_band(std::uint8_t* top, std::ptrdiff_t stride, int rows, int width, const FixedKernel& k,
                            int passes) {
    if (k.identity || passes <= 0 || rows <= 0 || width <= 0) return;
    std::uint16_t* a = prepare(width, k.radius + 1);
    // Step x of the strip holds pixel x of each of the band's rows.
    for (int r = 0; r < kStripPixels; ++r) {
        std::uint16_t* dst = a + 4 * r;
        if (r >= rows) {
            for (int x = 0; x < width; ++x) std::memset(dst + x * kStripLanes, 0, 8);
            continue;
        }
        const std::uint8_t* src = top + r * stride;
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < 4; ++c) dst[x * kStripLanes + c] = static_cast<std::uint16_t>(src[4 * x + c] << 8);
    }
    const std::uint16_t* result = run(a, width, k, passes);
    for (int r = 0; r < rows; ++r) {
        const std::uint16_t* from = result + 4 * r;
        std::uint8_t* to = top + r * stride;
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < 4; ++c)
                to[4 * x + c] = static_cast<std::uint8_t>((from[x * kStripLanes + c] + 128u) >> 8);
    }
}

}  // namespace fovea::sdof::detail
