#pragma once
// The local modes of the two-level renderer (thesis sections 2.3.2 and 3.2): how one
// style accumulates the samples of a ray segment, and the segment's representative.
// accumulate<Mode> is a template so that the ray caster's inner loop over a run of
// samples of one style is compiled per mode. Private to instruments/volume.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>

#include "instruments/volume/detail/frame.h"
#include "instruments/volume/detail/grid.h"
#include "instruments/volume/detail/isa.h"

namespace fovea::instruments::volume::detail {
inline namespace FOVEA_VOLUME_ISA {

struct Rgba {
    glm::vec3 rgb{0.0f};  // premultiplied
    float a = 0.0f;
    float value = std::nanf("");
    float rank = 0.0f;  // what MIP of MIP compares: the data maximum for MIP modes, else alpha
};

inline float ipow(float x, int n) {
    float r = 1.0f;
    while (n) {
        if (n & 1) r *= x;
        x *= x;
        n >>= 1;
    }
    return r;
}

// One ray in index space. Samples sit at t = (k + 1/2) step from the front of the
// volume box (t = 0), whatever part of the box is sampled, so skipping never moves one.
struct RayContext {
    const Frame& f;
    const Grid& grid;
    glm::vec3 origin, dir;  // index space, origin at the box entry; dir per world unit
    float t_back;           // where the ray leaves the box
    float inv_depth;        // 1 / t_back

    float t_of(int k) const { return (static_cast<float>(k) + 0.5f) * f.step; }
};

// Everything a sample offers, its value computed lazily and shared by the styles of a
// segment.
struct Sample {
    const Grid& grid;
    glm::vec3 p;  // index space
    float t;      // world distance from the box entry
    float depth;  // 0 at the front of the box, 1 at the back
    Grid::Cell cell;
    float v = -1.0f;

    Sample(const RayContext& ray, int k)
        : grid(ray.grid),
          p(ray.origin + ray.t_of(k) * ray.dir),
          t(ray.t_of(k)),
          depth(t * ray.inv_depth),
          cell(grid.cell(p)) {}
    float value() {
        if (v < 0.0f) v = grid.value_at(cell);
        return v;
    }
};

// The accumulation of one local mode along one segment.
struct Accumulator {
    Rgba sum;               // DVR and blended contours
    float best = -1.0f;     // MIP, local MIP, contour maxima
    float level = 0.0f;     // level lines
    float integral = 0.0f;  // x-ray, in normalised value * world length
    float prev = -1.0f;     // previous sample value in this segment (surface)
    bool done = false;
    bool hit = false;
    glm::vec3 hit_rgb{0.0f};
    float hit_value = 0.0f;
};

// What Blinn-Phong needs of a gradient g: g . light, g . half, g . forward and |g|^2
// (the normal is g / |g|, turned towards the viewer).
struct ShadingDots {
    float light, half, forward, length2;
};
inline ShadingDots shading_dots(const Frame& f, glm::vec3 g) {
    return {glm::dot(g, f.light), glm::dot(g, f.half), glm::dot(g, f.view.forward), glm::dot(g, g)};
}
#if defined(__SSE2__)
// The same from a gradient vector (Grid::gradient_vector): the three dot products as
// one matrix product with Frame::shading_rows.
inline ShadingDots shading_dots(const Frame& f, __m128 g) {
    const __m128 gx = _mm_shuffle_ps(g, g, _MM_SHUFFLE(0, 0, 0, 0)),
                 gy = _mm_shuffle_ps(g, g, _MM_SHUFFLE(1, 1, 1, 1)),
                 gz = _mm_shuffle_ps(g, g, _MM_SHUFFLE(2, 2, 2, 2));
    const __m128 dots = _mm_add_ps(_mm_add_ps(_mm_mul_ps(gx, _mm_load_ps(f.shading_rows[0])),
                                              _mm_mul_ps(gy, _mm_load_ps(f.shading_rows[1]))),
                                   _mm_mul_ps(gz, _mm_load_ps(f.shading_rows[2])));
    const __m128 sq = _mm_mul_ps(g, g);  // x^2 + y^2 + z^2 in lane 0, without lane 3
    const __m128 xz = _mm_add_ss(sq, _mm_movehl_ps(sq, sq));
    alignas(16) float d[4];
    _mm_store_ps(d, dots);
    return {d[0], d[1], d[2], _mm_cvtss_f32(_mm_add_ss(xz, _mm_shuffle_ps(sq, sq, 1)))};
}
#endif
// The dot products of the sample's interpolated gradient (a world gradient, in fractions
// of the largest one), which is never stored as a vec3 where SSE2 is there.
inline ShadingDots gradient_dots(const Frame& f, const Sample& smp) {
#if defined(__SSE2__)
    return shading_dots(f, smp.grid.gradient_vector(smp.cell));
#else
    return shading_dots(f, smp.grid.gradient_at(smp.cell));
#endif
}

inline glm::vec3 shade(const CompiledStyle& s, const ShadingDots& g, glm::vec3 base) {
    if (g.length2 < 1e-12f) return base * (s.ambient + s.diffuse);
    // Dividing the dot products by |g| normalises the normal; the sign turns it towards
    // the viewer (two-sided lighting).
    const float inv = (g.forward > 0.0f ? -1.0f : 1.0f) / std::sqrt(g.length2);
    const float diff = std::max(g.light * inv, 0.0f);
    const float spec =
        s.specular > 0.0f ? s.specular_of(std::clamp(g.half * inv, 0.0f, 1.0f)) : 0.0f;
    return glm::min(base * (s.ambient + s.diffuse * diff) + glm::vec3(s.specular * spec),
                    glm::vec3(1.0f));
}

// A surface hit: where and with which normal the ray meets the object (label surface)
// or the isovalue, between the previous sample and this one.
void surface_hit(const CompiledStyle& s, Accumulator& acc, Sample& smp, const RayContext& ray,
                 std::uint16_t object);

// Gradients are stored per index step with 1 / spacing applied at build time, so they
// are world gradients.
// Always inlined: GCC keeps the contour case out of line for its size, and the call
// per sample then costs as much as a tenth of what the sample does.
template <LocalMode M>
[[gnu::always_inline]] inline void accumulate(const CompiledStyle& s, Accumulator& acc, Sample& smp,
                                              const RayContext& ray, std::uint16_t object) {
    if constexpr (M == LocalMode::Dvr) {
        const float v = smp.value();
        const float a = s.alpha[static_cast<std::size_t>(v * (kLutSize - 1) + 0.5f)];
        if (a <= 0.0f) return;
        const glm::vec3 c = s.shaded ? shade(s, gradient_dots(ray.f, smp), s.colour) : s.colour;
        const float w = (1.0f - acc.sum.a) * a;
        acc.sum.rgb += w * c;
        acc.sum.a += w;
        if (acc.sum.a > 0.995f) acc.done = true;
    } else if constexpr (M == LocalMode::Mip) {
        const float v = smp.value();
        if (v > acc.best) acc.best = v;
        if (acc.best >= s.saturation) acc.done = true;  // nothing in this object is larger
    } else if constexpr (M == LocalMode::LocalMip) {
        const float v = smp.value();
        // The first local maximum above the threshold (thesis Fig. 3.3).
        if (v >= acc.best)
            acc.best = v;
        else if (acc.best >= s.lmip_threshold)
            acc.done = true;
    } else if constexpr (M == LocalMode::Xray) {
        acc.integral += smp.value() * ray.f.step;
    } else if constexpr (M == LocalMode::Surface) {
        if (!s.label_surface) {
            const float v = smp.value();
            if (v < s.iso) {
                acc.prev = v;
                return;
            }
        }
        surface_hit(s, acc, smp, ray, object);
    } else {
        if (s.gradient_skip_q >= 0 && smp.grid.magnitude_bound(smp.cell) <= s.gradient_skip_q) {
            // g() = 0 here (no contour, no level line): the gw <= 0 case below.
            if (s.contour == ContourVariant::LocalMip && acc.best >= s.lmip_threshold)
                acc.done = true;
            return;
        }
        const ShadingDots d = gradient_dots(ray.f, smp);
        const float mag = std::sqrt(d.length2);
        const float gw = s.gradient_window(mag);
        if (s.level_lines > 0) {
            const int idx = static_cast<int>(smp.p[s.level_axis] + 0.5f);
            if (idx % s.level_lines == 0) acc.level = std::max(acc.level, gw);
        }
        if (gw <= 0.0f) {
            if (s.contour == ContourVariant::LocalMip && acc.best >= s.lmip_threshold)
                acc.done = true;
            return;
        }
        // Formula 3.2: I = g(|grad|) * (1 - |n . V|)^n.
        const float cosv = std::abs(d.forward) / mag;
        float intensity = gw * ipow(1.0f - std::min(cosv, 1.0f), s.exponent);
        switch (s.contour) {
            case ContourVariant::Mip:
                acc.best = std::max(acc.best, intensity);
                break;
            case ContourVariant::DepthCued:
                intensity *= 1.0f - s.depth_cue * smp.depth;
                acc.best = std::max(acc.best, intensity);
                break;
            case ContourVariant::LocalMip:
                if (intensity >= acc.best)
                    acc.best = intensity;
                else if (acc.best >= s.lmip_threshold)
                    acc.done = true;
                break;
            case ContourVariant::AlphaBlended: {
                // Colour from g, opacity from I (section 3.2, Fig. 3.2d).
                const float a = std::min(intensity, 1.0f);
                const float w = (1.0f - acc.sum.a) * a;
                acc.sum.rgb += w * gw * s.colour;
                acc.sum.a += w;
                if (acc.sum.a > 0.995f) acc.done = true;
                break;
            }
        }
    }
}

// Runs style `s` over samples [k, k_stop) of one segment until it is done; the number of
// samples taken.
template <LocalMode M>
int march(const CompiledStyle& s, Accumulator& acc, const RayContext& ray, int k, int k_stop,
          std::uint16_t object) {
    const int k0 = k;
    for (; k < k_stop;) {
        Sample smp(ray, k++);
        accumulate<M>(s, acc, smp, ray, object);
        if (acc.done) break;
        if constexpr (M == LocalMode::Surface) acc.prev = smp.v >= 0.0f ? smp.v : 0.0f;
    }
    return k - k0;
}

inline void accumulate_any(const CompiledStyle& s, Accumulator& acc, Sample& smp,
                           const RayContext& ray, std::uint16_t object) {
    switch (s.mode) {
        case LocalMode::Dvr:
            accumulate<LocalMode::Dvr>(s, acc, smp, ray, object);
            return;
        case LocalMode::Mip:
            accumulate<LocalMode::Mip>(s, acc, smp, ray, object);
            return;
        case LocalMode::LocalMip:
            accumulate<LocalMode::LocalMip>(s, acc, smp, ray, object);
            return;
        case LocalMode::Surface:
            accumulate<LocalMode::Surface>(s, acc, smp, ray, object);
            return;
        case LocalMode::Xray:
            accumulate<LocalMode::Xray>(s, acc, smp, ray, object);
            return;
        case LocalMode::Contour:
            accumulate<LocalMode::Contour>(s, acc, smp, ray, object);
            return;
    }
}

Rgba representative(const CompiledStyle& s, const Accumulator& acc, const RenderVolume& vol);

}  // namespace FOVEA_VOLUME_ISA
}  // namespace fovea::instruments::volume::detail
