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
void box_pass_line(const std::uint8_t* __restrict in, std::uint8_t* __restrict out, int count, const FixedKernel& k) {
    const int r = k.radius;
    const std::uint32_t inner = k.inner, edge = k.edge;
    std::uint32_t s[4] = {0, 0, 0, 0};
    for (int i = -r; i <= r; ++i)
        for (int c = 0; c < 4; ++c) s[c] += in[4 * i + c];
    const std::uint8_t* lead = in + 4 * (r + 1);    // enters the window after this pixel
    const std::uint8_t* trail = in - 4 * r;         // leaves it
    const std::uint8_t* behind = in - 4 * (r + 1);  // the edge tap on the other side
    for (int x = 0; x < count; ++x) {
        for (int c = 0; c < 4; ++c) {
            const std::uint32_t e = std::uint32_t{behind[c]} + lead[c];
            out[c] = static_cast<std::uint8_t>((s[c] * inner + e * edge + 0x8000u) >> 16);
            s[c] += std::uint32_t{lead[c]} - trail[c];
        }
        lead += 4, trail += 4, behind += 4, out += 4;
    }
}

FOVEA_SDOF_CLONES
void box_pass_strip(const std::uint8_t* __restrict in, std::uint8_t* __restrict out, int rows, const FixedKernel& k) {
    const int r = k.radius;
    const std::uint32_t inner = k.inner, edge = k.edge;
    std::uint32_t s[kStripBytes] = {};
    for (int i = -r; i <= r; ++i)
        for (int j = 0; j < kStripBytes; ++j) s[j] += in[i * kStripBytes + j];
    const std::uint8_t* lead = in + (r + 1) * kStripBytes;
    const std::uint8_t* trail = in - r * kStripBytes;
    const std::uint8_t* behind = in - (r + 1) * kStripBytes;
    for (int y = 0; y < rows; ++y) {
        for (int j = 0; j < kStripBytes; ++j) {
            const std::uint32_t e = std::uint32_t{behind[j]} + lead[j];
            out[j] = static_cast<std::uint8_t>((s[j] * inner + e * edge + 0x8000u) >> 16);
            s[j] += std::uint32_t{lead[j]} - trail[j];
        }
        lead += kStripBytes, trail += kStripBytes, behind += kStripBytes, out += kStripBytes;
    }
}

std::uint8_t* LineScratch::prepare(int count, int item_bytes, int guard) {
    const std::size_t guard_bytes = static_cast<std::size_t>(guard) * item_bytes;
    const std::size_t body = static_cast<std::size_t>(count) * item_bytes;
    half_ = body + 2 * guard_bytes;
    if (buffer_.size() < 2 * half_) buffer_.resize(2 * half_);
    std::uint8_t* a = buffer_.data();
    for (std::uint8_t* base : {a, a + half_}) {
        std::memset(base, 0, guard_bytes);
        std::memset(base + guard_bytes + body, 0, guard_bytes);
    }
    return a + guard_bytes;
}

void LineScratch::blur_row(std::uint8_t* row, int width, const FixedKernel& k, int passes) {
    if (k.identity || passes <= 0 || width <= 0) return;
    std::uint8_t* a = prepare(width, 4, k.radius + 1);
    std::uint8_t* b = a + half_;
    std::memcpy(a, row, static_cast<std::size_t>(width) * 4);
    const std::uint8_t* src = a;
    for (int p = 0; p < passes; ++p) {
        std::uint8_t* dst = p == passes - 1 ? row : (src == a ? b : a);
        box_pass_line(src, dst, width, k);
        src = dst;
    }
}

void LineScratch::blur_band(std::uint8_t* top, std::ptrdiff_t stride, int rows, int width, const FixedKernel& k,
                            int passes) {
    if (k.identity || passes <= 0 || rows <= 0 || width <= 0) return;
    std::uint8_t* a = prepare(width, kStripBytes, k.radius + 1);
    std::uint8_t* b = a + half_;
    // Strip row x holds pixel x of each of the band's rows.
    for (int r = 0; r < kStripPixels; ++r) {
        std::uint8_t* dst = a + 4 * r;
        if (r >= rows) {
            for (int x = 0; x < width; ++x) std::memset(dst + x * kStripBytes, 0, 4);
            continue;
        }
        const std::uint8_t* src = top + r * stride;
        for (int x = 0; x < width; ++x) std::memcpy(dst + x * kStripBytes, src + 4 * x, 4);
    }
    std::uint8_t* src = a;
    for (int p = 0; p < passes; ++p) {
        std::uint8_t* dst = src == a ? b : a;
        box_pass_strip(src, dst, width, k);
        src = dst;
    }
    for (int r = 0; r < rows; ++r) {
        const std::uint8_t* from = src + 4 * r;
        std::uint8_t* to = top + r * stride;
        for (int x = 0; x < width; ++x) std::memcpy(to + 4 * x, from + x * kStripBytes, 4);
    }
}

void LineScratch::blur_strip(std::uint8_t* top, std::ptrdiff_t stride, int rows, int width, const FixedKernel& k,
                             int passes) {
    if (k.identity || passes <= 0 || rows <= 0 || width <= 0) return;
    std::uint8_t* a = prepare(rows, kStripBytes, k.radius + 1);
    std::uint8_t* b = a + half_;
    const std::size_t used = static_cast<std::size_t>(width) * 4;
    for (int y = 0; y < rows; ++y) {
        std::memcpy(a + y * kStripBytes, top + y * stride, used);
        if (used < kStripBytes) std::memset(a + y * kStripBytes + used, 0, kStripBytes - used);
    }
    std::uint8_t* src = a;
    for (int p = 0; p < passes; ++p) {
        std::uint8_t* dst = src == a ? b : a;
        box_pass_strip(src, dst, rows, k);
        src = dst;
    }
    for (int y = 0; y < rows; ++y) std::memcpy(top + y * stride, src + y * kStripBytes, used);
}

}  // namespace fovea::sdof::detail
