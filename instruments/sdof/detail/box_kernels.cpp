#include "instruments/sdof/detail/box_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "instruments/sdof/detail/simd.h"

namespace fovea::instruments::sdof::detail {

FixedKernel fixed(const BoxKernel& k) {
    FixedKernel f;
    f.radius = k.radius;
    f.identity = k.identity();
    if (f.identity) return f;
    f.narrow = k.radius <= kNarrowRadius;
    const double n = k.size();
    f.inner = static_cast<std::uint32_t>(std::floor(65536.0 / n));
    f.edge = static_cast<std::uint32_t>(std::floor(65536.0 * k.edge / n));
    f.inner16 = static_cast<std::uint16_t>(std::min<std::uint32_t>(f.inner, 65535));
    f.edge16 = static_cast<std::uint16_t>(std::min<std::uint32_t>(f.edge, 65535));
    return f;
}

namespace {

// 8.4 samples: at most 15 taps of 4080 sum to 61,200, and 2^16 / n fits 16 bits for
// n > 1, so everything stays in 16-bit lanes (twice as many per vector).
FOVEA_SDOF_CLONES
void pass_narrow(const std::uint16_t* __restrict in, std::uint16_t* __restrict out, int steps,
                 const FixedKernel& k) {
    const int r = k.radius;
    const std::uint16_t inner = k.inner16, edge = k.edge16;
    std::uint16_t s[kStripLanes] = {};
    for (int i = -r; i <= r; ++i)
        for (int j = 0; j < kStripLanes; ++j)
            s[j] = static_cast<std::uint16_t>(s[j] + in[i * kStripLanes + j]);
    const std::uint16_t* lead = in + (r + 1) * kStripLanes;    // enters the window after this step
    const std::uint16_t* trail = in - r * kStripLanes;         // leaves it
    const std::uint16_t* behind = in - (r + 1) * kStripLanes;  // the edge tap on the other side
    for (int y = 0; y < steps; ++y) {
        for (int j = 0; j < kStripLanes; ++j) {
            const auto e = static_cast<std::uint16_t>(behind[j] + lead[j]);
            const auto a = static_cast<std::uint16_t>((std::uint32_t{s[j]} * inner) >> 16);
            const auto b = static_cast<std::uint16_t>((std::uint32_t{e} * edge) >> 16);
            // +1 makes up for the two truncations, but not where nothing is: transparent
            // stays exactly transparent, so a result never depends on how much empty
            // margin surrounds it.
            out[j] = static_cast<std::uint16_t>(a + b + ((s[j] | e) != 0));
            s[j] = static_cast<std::uint16_t>(s[j] + lead[j] - trail[j]);
        }
        lead += kStripLanes, trail += kStripLanes, behind += kStripLanes, out += kStripLanes;
    }
}

// 8.8 samples: a 32-bit sum; the largest product sum is 65,280 * 2^16 < 2^32.
FOVEA_SDOF_CLONES
void pass_wide(const std::uint16_t* __restrict in, std::uint16_t* __restrict out, int steps,
               const FixedKernel& k) {
    const int r = k.radius;
    const std::uint32_t inner = k.inner, edge = k.edge;
    std::uint32_t s[kStripLanes] = {};
    for (int i = -r; i <= r; ++i)
        for (int j = 0; j < kStripLanes; ++j) s[j] += in[i * kStripLanes + j];
    const std::uint16_t* lead = in + (r + 1) * kStripLanes;
    const std::uint16_t* trail = in - r * kStripLanes;
    const std::uint16_t* behind = in - (r + 1) * kStripLanes;
    for (int y = 0; y < steps; ++y) {
        for (int j = 0; j < kStripLanes; ++j) {
            const std::uint32_t e = std::uint32_t{behind[j]} + lead[j];
            out[j] = static_cast<std::uint16_t>((s[j] * inner + e * edge + 0x8000u) >> 16);
            s[j] += std::uint32_t{lead[j]} - trail[j];
        }
        lead += kStripLanes, trail += kStripLanes, behind += kStripLanes, out += kStripLanes;
    }
}

}  // namespace

void box_pass_strip(const std::uint16_t* in, std::uint16_t* out, int steps, const FixedKernel& k) {
    if (k.narrow)
        pass_narrow(in, out, steps, k);
    else
        pass_wide(in, out, steps, k);
}

namespace {
// 8-bit channels to 8.8 samples and back (rounded). Inlined into their loops: at one
// strip step per call, a dispatched call would cost more than the work.
// 8-bit channels to 8.4 or 8.8 samples and back (rounded), over whole strips at once:
// long runs, so the dispatched, vectorised variants pay off.
template <int Shift>
FOVEA_SDOF_CLONES void widen_as(const std::uint8_t* __restrict src, std::uint16_t* __restrict dst,
                                std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) dst[i] = static_cast<std::uint16_t>(src[i] << Shift);
}
template <int Shift>
FOVEA_SDOF_CLONES void narrow_as(const std::uint16_t* __restrict src, std::uint8_t* __restrict dst,
                                 std::size_t n) {
    for (std::size_t i = 0; i < n; ++i)
        dst[i] = static_cast<std::uint8_t>((src[i] + (1u << (Shift - 1))) >> Shift);
}
void widen(const std::uint8_t* src, std::uint16_t* dst, std::size_t n, int shift) {
    if (shift == 4)
        widen_as<4>(src, dst, n);
    else
        widen_as<8>(src, dst, n);
}
void narrow(const std::uint16_t* src, std::uint8_t* dst, std::size_t n, int shift) {
    if (shift == 4)
        narrow_as<4>(src, dst, n);
    else
        narrow_as<8>(src, dst, n);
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

const std::uint16_t* LineScratch::run(std::uint16_t* a, int steps, const FixedKernel& k,
                                      int passes) {
    std::uint16_t* b = a + half_;
    std::uint16_t* src = a;
    for (int p = 0; p < passes; ++p) {
        std::uint16_t* dst = src == a ? b : a;
        box_pass_strip(src, dst, steps, k);
        src = dst;
    }
    return src;
}

void LineScratch::blur_strip(std::uint8_t* top, std::ptrdiff_t stride, int rows, int width,
                             const FixedKernel& k, int passes) {
    if (k.identity || passes <= 0 || rows <= 0 || width <= 0) return;
    std::uint16_t* a = prepare(rows, k.radius + 1);
    const std::size_t lanes = static_cast<std::size_t>(rows) * kStripLanes;
    if (bytes_.size() < lanes) bytes_.resize(lanes);
    const std::size_t used = static_cast<std::size_t>(width) * 4;
    for (int y = 0; y < rows; ++y) {
        std::uint8_t* step = bytes_.data() + y * kStripLanes;
        std::memcpy(step, top + y * stride, used);
        if (used < kStripLanes) std::memset(step + used, 0, kStripLanes - used);
    }
    widen(bytes_.data(), a, lanes, k.shift());
    const std::uint16_t* result = run(a, rows, k, passes);
    narrow(result, bytes_.data(), lanes, k.shift());
    for (int y = 0; y < rows; ++y)
        std::memcpy(top + y * stride, bytes_.data() + y * kStripLanes, used);
}

namespace {

using Quad = std::uint32_t __attribute__((vector_size(16)));  // four RGBA pixels

inline Quad load_quad(const std::uint8_t* p) {
    Quad q;
    std::memcpy(&q, p, sizeof q);
    return q;
}
inline void store_quad(std::uint8_t* p, Quad q) {
    std::memcpy(p, &q, sizeof q);
}

// 4 x 4 pixels: rows in, columns out (its own inverse).
inline void transpose(Quad& a, Quad& b, Quad& c, Quad& d) {
    const Quad ab_lo = __builtin_shufflevector(a, b, 0, 4, 1, 5),
               ab_hi = __builtin_shufflevector(a, b, 2, 6, 3, 7);
    const Quad cd_lo = __builtin_shufflevector(c, d, 0, 4, 1, 5),
               cd_hi = __builtin_shufflevector(c, d, 2, 6, 3, 7);
    a = __builtin_shufflevector(ab_lo, cd_lo, 0, 1, 4, 5);
    b = __builtin_shufflevector(ab_lo, cd_lo, 2, 3, 6, 7);
    c = __builtin_shufflevector(ab_hi, cd_hi, 0, 1, 4, 5);
    d = __builtin_shufflevector(ab_hi, cd_hi, 2, 3, 6, 7);
}

// Band rows (`row[r]`, r < 16) to strip steps (step x = pixel x of every row) and back,
// four by four pixels; `strip` holds kStripLanes bytes per step.
void gather(const std::uint8_t* const* row, int width, std::uint8_t* strip) {
    int x = 0;
    for (; x + 4 <= width; x += 4)
        for (int g = 0; g < kStripPixels; g += 4) {
            Quad q0 = load_quad(row[g] + 4 * x), q1 = load_quad(row[g + 1] + 4 * x);
            Quad q2 = load_quad(row[g + 2] + 4 * x), q3 = load_quad(row[g + 3] + 4 * x);
            transpose(q0, q1, q2, q3);
            std::uint8_t* at = strip + x * kStripLanes + 4 * g;
            store_quad(at, q0), store_quad(at + kStripLanes, q1);
            store_quad(at + 2 * kStripLanes, q2), store_quad(at + 3 * kStripLanes, q3);
        }
    for (; x < width; ++x)
        for (int r = 0; r < kStripPixels; ++r)
            std::memcpy(strip + x * kStripLanes + 4 * r, row[r] + 4 * x, 4);
}

void scatter(const std::uint8_t* strip, int width, std::uint8_t* const* row, int rows) {
    const int whole = rows & ~3;  // rows in complete groups of four
    int x = 0;
    for (; x + 4 <= width; x += 4)
        for (int g = 0; g < whole; g += 4) {
            const std::uint8_t* at = strip + x * kStripLanes + 4 * g;
            Quad q0 = load_quad(at), q1 = load_quad(at + kStripLanes);
            Quad q2 = load_quad(at + 2 * kStripLanes), q3 = load_quad(at + 3 * kStripLanes);
            transpose(q0, q1, q2, q3);
            store_quad(row[g] + 4 * x, q0), store_quad(row[g + 1] + 4 * x, q1);
            store_quad(row[g + 2] + 4 * x, q2), store_quad(row[g + 3] + 4 * x, q3);
        }
    for (int r = 0; r < rows; ++r)
        for (int xx = r < whole ? x : 0; xx < width; ++xx)
            std::memcpy(row[r] + 4 * xx, strip + xx * kStripLanes + 4 * r, 4);
}

}  // namespace

void LineScratch::blur_band(std::uint8_t* top, std::ptrdiff_t stride, int rows, int width,
                            const FixedKernel& k, int passes) {
    if (k.identity || passes <= 0 || rows <= 0 || width <= 0) return;
    std::uint16_t* a = prepare(width, k.radius + 1);
    const std::size_t lanes = static_cast<std::size_t>(width) * kStripLanes;
    if (bytes_.size() < lanes) bytes_.resize(lanes);
    // Rows past a short band read a row of zeros.
    if (rows < kStripPixels && zero_row_.size() < static_cast<std::size_t>(width) * 4)
        zero_row_.resize(static_cast<std::size_t>(width) * 4, 0);  // never written: stays zero
    std::uint8_t* row[kStripPixels];
    for (int r = 0; r < kStripPixels; ++r) row[r] = r < rows ? top + r * stride : zero_row_.data();
    gather(row, width, bytes_.data());
    widen(bytes_.data(), a, lanes, k.shift());
    const std::uint16_t* result = run(a, width, k, passes);
    narrow(result, bytes_.data(), lanes, k.shift());
    scatter(bytes_.data(), width, row, rows);
}

}  // namespace fovea::instruments::sdof::detail
