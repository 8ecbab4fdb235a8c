#pragma once
// Reading the grids of a RenderVolume at points of index space: trilinear in value and
// gradient (bordered grids), nearest-neighbour in label (the brick-by-brick object map:
// labels have no in-between values). Private to instruments/volume; any thread.

#include <algorithm>
#include <cstdint>
#include <cstring>

#if defined(__AVX2__)
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <glm/vec3.hpp>

#include "instruments/volume/detail/isa.h"
#include "instruments/volume/render_volume.h"

namespace fovea::instruments::volume::detail {
inline namespace FOVEA_VOLUME_ISA {

struct Grid {
    const std::uint16_t* value;
    const std::uint16_t* labels;  // brick by brick: RenderVolume::objects_by_brick()
    const std::int8_t* grad;
    const std::uint8_t* grad_bound;
    glm::ivec3 n;
    std::size_t sy, sz;  // strides of j and k in the bordered grids
    int bricks_x, bricks_xy;

    explicit Grid(const RenderVolume& vol)
        : value(vol.intensity()),
          labels(vol.objects_by_brick()),
          grad(vol.gradients()),
          grad_bound(vol.gradient_bound()),
          n(vol.dims()),
          sy(vol.stride_y()),
          sz(vol.stride_z()),
          bricks_x(vol.brick_dims().x),
          bricks_xy(vol.brick_dims().x * vol.brick_dims().y) {}

    // The object of voxel (i, j, k) of the box.
    std::uint16_t label_of(int i, int j, int k) const {
        return labels[RenderVolume::object_slot(i, j, k, bricks_x, bricks_xy)];
    }
    // The object of the voxel nearest to p (p in the box, or a rounding error beyond it).
    std::uint16_t nearest_label(glm::vec3 p) const {
        auto at = [](float x, int size) {
            return std::clamp(static_cast<int>(x + 0.5f), 0, size - 1);
        };
        return label_of(at(p.x, n.x), at(p.y, n.y), at(p.z, n.z));
    }

    // The lower corner of the cell around p (a bordered index) and the weights.
    struct Cell {
        std::size_t base;
        float fx, fy, fz;
    };
    // p in the box [-0.5, n - 0.5]^3, or a rounding error beyond it: the border holds
    // the faces, so p + 1 has a cell in the bordered grid and needs no clamping.
    Cell cell(glm::vec3 p) const {
        const float x = p.x + 1.0f, y = p.y + 1.0f, z = p.z + 1.0f;
        const int i = static_cast<int>(x), j = static_cast<int>(y), k = static_cast<int>(z);
        return {static_cast<std::size_t>(i) + static_cast<std::size_t>(j) * sy +
                    static_cast<std::size_t>(k) * sz,
                x - static_cast<float>(i), y - static_cast<float>(j), z - static_cast<float>(k)};
    }
    // Any p: clamped onto the grid first (label surfaces probe a voxel beyond a hit).
    Cell clamped_cell(glm::vec3 p) const {
        const glm::vec3 q = glm::clamp(p + 1.0f, glm::vec3(0.0f), glm::vec3(n + 1));
        const int i = std::min(static_cast<int>(q.x), n.x),
                  j = std::min(static_cast<int>(q.y), n.y),
                  k = std::min(static_cast<int>(q.z), n.z);
        return {static_cast<std::size_t>(i) + static_cast<std::size_t>(j) * sy +
                    static_cast<std::size_t>(k) * sz,
                q.x - static_cast<float>(i), q.y - static_cast<float>(j),
                q.z - static_cast<float>(k)};
    }

    // Normalised value (0..1).
    float value_at(const Cell& c) const {
        const std::uint16_t* v = value + c.base;
#if defined(__SSE2__)
        // The cell's four x-pairs (rows j and j + 1 of slices k and k + 1) side by side:
        // the x step in one vector operation instead of four. Integer-valued floats, so
        // the differences are exact and the result equals the scalar code's.
        auto pair = [](const std::uint16_t* at) {
            std::int32_t word;
            std::memcpy(&word, at, 4);
            return _mm_cvtsi32_si128(word);
        };
        const __m128i rows =
            _mm_unpacklo_epi64(_mm_unpacklo_epi32(pair(v), pair(v + sy)),
                               _mm_unpacklo_epi32(pair(v + sz), pair(v + sz + sy)));
        const __m128i zero = _mm_setzero_si128();
        const __m128 lo =
            _mm_cvtepi32_ps(_mm_unpacklo_epi16(rows, zero));  // row j, k; row j + 1, k
        const __m128 hi = _mm_cvtepi32_ps(_mm_unpackhi_epi16(rows, zero));  // the same at k + 1
        const __m128 x0 = _mm_shuffle_ps(lo, hi, _MM_SHUFFLE(2, 0, 2, 0));
        const __m128 x1 = _mm_shuffle_ps(lo, hi, _MM_SHUFFLE(3, 1, 3, 1));
        // c00 c10 c01 c11, as below
        const __m128 cx = _mm_add_ps(x0, _mm_mul_ps(_mm_sub_ps(x1, x0), _mm_set1_ps(c.fx)));
        const __m128 y0 = _mm_shuffle_ps(cx, cx, _MM_SHUFFLE(2, 0, 2, 0));  // c00 c01
        const __m128 y1 = _mm_shuffle_ps(cx, cx, _MM_SHUFFLE(3, 1, 3, 1));  // c10 c11
        const __m128 cy = _mm_add_ps(y0, _mm_mul_ps(_mm_sub_ps(y1, y0), _mm_set1_ps(c.fy)));
        const float c0 = _mm_cvtss_f32(cy), c1 = _mm_cvtss_f32(_mm_shuffle_ps(cy, cy, 1));
        return (c0 + (c1 - c0) * c.fz) * (1.0f / 65535.0f);
#else
        const float c00 = v[0] + (v[1] - v[0]) * c.fx, c10 = v[sy] + (v[sy + 1] - v[sy]) * c.fx;
        const float c01 = v[sz] + (v[sz + 1] - v[sz]) * c.fx;
        const float c11 = v[sz + sy] + (v[sz + sy + 1] - v[sz + sy]) * c.fx;
        const float c0 = c00 + (c10 - c00) * c.fy, c1 = c01 + (c11 - c01) * c.fy;
        return (c0 + (c1 - c0) * c.fz) * (1.0f / 65535.0f);
#endif
    }
#if defined(__AVX2__) && defined(__FMA__)
    // Interpolated quantised gradient (x, y, z lanes; the fourth is not used), in
    // fractions of the largest gradient. A cell row's two voxels, (gx, gy, gz, |g|) bytes
    // each (eight adjacent bytes), become eight float lanes in two instructions; the y
    // and z steps then run on both voxels at once and the x step between the halves.
    __m128 gradient_vector(const Cell& c) const {
        const std::int8_t* q = grad + c.base * 4;
        const std::size_t y = sy * 4, z = sz * 4;
        auto row = [](const std::int8_t* v) {
            return _mm256_cvtepi32_ps(
                _mm256_cvtepi8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(v))));
        };
        auto lerp = [](__m256 a, __m256 b, float w) {
            return _mm256_fmadd_ps(_mm256_sub_ps(b, a), _mm256_set1_ps(w), a);
        };
        const __m256 yz =
            lerp(lerp(row(q), row(q + y), c.fy), lerp(row(q + z), row(q + z + y), c.fy), c.fz);
        const __m128 a = _mm256_castps256_ps128(yz), b = _mm256_extractf128_ps(yz, 1);
        return _mm_mul_ps(_mm_fmadd_ps(_mm_sub_ps(b, a), _mm_set1_ps(c.fx), a),
                          _mm_set1_ps(1.0f / 127.0f));
    }
#elif defined(__SSE2__)
    // Interpolated quantised gradient (x, y, z lanes; the fourth is not used), in
    // fractions of the largest gradient.
    __m128 gradient_vector(const Cell& c) const {
        const std::int8_t* q = grad + c.base * 4;
        const std::size_t y = sy * 4, z = sz * 4;
        // A cell row's two voxels, (gx, gy, gz, |g|) bytes each (eight adjacent bytes),
        // sign-extended into four float lanes per voxel; the fourth lane is not used.
        auto lerp = [](__m128 a, __m128 b, __m128 w) {
            return _mm_add_ps(a, _mm_mul_ps(_mm_sub_ps(b, a), w));
        };
        const __m128 fx = _mm_set1_ps(c.fx), fy = _mm_set1_ps(c.fy), fz = _mm_set1_ps(c.fz);
        auto row = [&](const std::int8_t* v) {
            const __m128i bytes = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(v));
            const __m128i words = _mm_unpacklo_epi8(bytes, bytes);
            const __m128 a = _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpacklo_epi16(words, words), 24));
            const __m128 b = _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpackhi_epi16(words, words), 24));
            return lerp(a, b, fx);
        };
        const __m128 c00 = row(q), c10 = row(q + y), c01 = row(q + z), c11 = row(q + z + y);
        return _mm_mul_ps(lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz),
                          _mm_set1_ps(1.0f / 127.0f));
    }
#endif
    // Interpolated quantised gradient, in fractions of the largest gradient.
    glm::vec3 gradient_at(const Cell& c) const {
#if defined(__SSE2__)
        alignas(16) float out[4];
        _mm_store_ps(out, gradient_vector(c));
        return {out[0], out[1], out[2]};
#else
        const std::int8_t* q = grad + c.base * 4;
        const std::size_t y = sy * 4, z = sz * 4;
        auto lerp_x = [&](const std::int8_t* a, int axis) {
            return static_cast<float>(a[axis]) + static_cast<float>(a[axis + 4] - a[axis]) * c.fx;
        };
        glm::vec3 g;
        for (int axis = 0; axis < 3; ++axis) {
            const float c00 = lerp_x(q, axis), c10 = lerp_x(q + y, axis);
            const float c01 = lerp_x(q + z, axis), c11 = lerp_x(q + z + y, axis);
            const float c0 = c00 + (c10 - c00) * c.fy, c1 = c01 + (c11 - c01) * c.fy;
            g[axis] = c0 + (c1 - c0) * c.fz;
        }
        return g * (1.0f / 127.0f);
#endif
    }
    // The largest stored magnitude byte of the cell's eight voxels (one read).
    int magnitude_bound(const Cell& c) const {
        return grad_bound[c.base];
    }
    // Trilinear indicator of `object` (1 inside its voxels), for label surfaces.
    float mask_at(glm::vec3 p, std::uint16_t object) const {
        // The cell as clamped_cell() finds it in the bordered grids: corner c of axis a
        // at bordered index i + c, which is voxel clamp(i + c - 1) of the box.
        const glm::vec3 q = glm::clamp(p + 1.0f, glm::vec3(0.0f), glm::vec3(n + 1));
        int at[3][2];
        float w[3][2];
        for (int a = 0; a < 3; ++a) {
            const int i = std::min(static_cast<int>(q[a]), n[a]);
            at[a][0] = std::max(i - 1, 0), at[a][1] = std::min(i, n[a] - 1);
            w[a][1] = q[a] - static_cast<float>(i), w[a][0] = 1.0f - w[a][1];
        }
        float m = 0.0f;
        for (int c = 0; c < 8; ++c)
            if (label_of(at[0][c & 1], at[1][c >> 1 & 1], at[2][c >> 2]) == object)
                m += w[0][c & 1] * w[1][c >> 1 & 1] * w[2][c >> 2];
        return m;
    }
    glm::vec3 mask_gradient(glm::vec3 p, std::uint16_t object) const {
        return glm::vec3(
            mask_at(p + glm::vec3(1, 0, 0), object) - mask_at(p - glm::vec3(1, 0, 0), object),
            mask_at(p + glm::vec3(0, 1, 0), object) - mask_at(p - glm::vec3(0, 1, 0), object),
            mask_at(p + glm::vec3(0, 0, 1), object) - mask_at(p - glm::vec3(0, 0, 1), object));
    }
};

}  // namespace FOVEA_VOLUME_ISA
}  // namespace fovea::instruments::volume::detail
