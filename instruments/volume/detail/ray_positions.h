#pragma once
// The positions of a ray by key, for the x86-64-v3 ray caster (detail/ray_caster.cpp):
// the brick of each position's nearest voxel, and in bricks of several objects that
// voxel's label and the clipped side of the object's planes, 64 positions at a time
// with gathers; the caster then samples the runs between the changes. Also where a
// position is clipped, which both ray casters use. Private to instruments/volume.

#include <algorithm>
#include <bit>
#include <cstdint>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include "instruments/volume/detail/frame.h"
#include "instruments/volume/detail/isa.h"
#include "instruments/volume/detail/local_modes.h"

namespace fovea::instruments::volume::detail {
inline namespace FOVEA_VOLUME_ISA {

// Whether position t of a ray is on the clipped side of a plane that applies to
// `object` (1) or not (0): plane p's function along the ray is plane_at0[p] +
// plane_slope[p] t.
inline int clipped_side(const Frame& f, const float* plane_at0, const float* plane_slope,
                        std::uint16_t object, float t) {
    if (const std::uint32_t bits = f.object_planes[object])
        for (std::size_t p = 0; p < f.planes.size(); ++p)
            if ((bits >> p & 1u) && plane_at0[p] + plane_slope[p] * t > 0.0f) return 1;
    return 0;
}

#if defined(__AVX2__)
// Up to kChunk positions of a ray, classified: each one's key (object * 2 + clipped, or
// one of Frame's inactive codes) and brick, and where they change.
constexpr int kChunk = 64;
struct Chunk {
    alignas(32) std::int32_t key[kChunk];
    alignas(32) std::int32_t brick[kChunk];
    std::uint64_t key_change = 0, brick_change = 0;  // bit i: position i + 1 differs from i
};

// The length of the run of positions from i (before `end`) up to the next change.
inline int run_length(std::uint64_t change, int i, int end) {
    // (The top bit stands in for "no change left": then the rest.)
    return std::min(std::countr_zero(change >> i | std::uint64_t{1} << 63) + 1, end - i);
}

// A ray's origin and direction in every lane, once per ray rather than per chunk.
struct RayLanes {
    __m256 ox, oy, oz, dx, dy, dz;
    RayLanes() = default;
    explicit RayLanes(const RayContext& ray)
        : ox(_mm256_set1_ps(ray.origin.x)),
          oy(_mm256_set1_ps(ray.origin.y)),
          oz(_mm256_set1_ps(ray.origin.z)),
          dx(_mm256_set1_ps(ray.dir.x)),
          dy(_mm256_set1_ps(ray.dir.y)),
          dz(_mm256_set1_ps(ray.dir.z)) {}
};

// Positions [k, k + n) (n <= kChunk) by the brick of each one's nearest voxel, and
// in mixed bricks by that voxel's label and the clipped side of the object's planes.
// A brick owns the positions nearest to its voxels, so no position is classified by
// a neighbouring brick, however the ray meets the faces. Lanes past n classify
// positions beyond the run; their bits are never read.
inline void classify_positions(const Frame& f, const RayContext& ray, const RayLanes& lanes,
                               const float* plane_at0, const float* plane_slope, int k, int n,
                               Chunk& c) {
    const glm::ivec3 dims = f.volume->dims(), bdims = f.volume->brick_dims();
    constexpr int kShift = std::countr_zero(static_cast<unsigned>(RenderVolume::kBrick));
    c.key_change = c.brick_change = 0;
    // Bit j of a group's `differs`: position i + j has another key (brick) than
    // position i + j - 1, so it goes to bit i + j - 1 of the change masks (the first
    // position's bit drops out).
    auto add_changes = [&c](int i, unsigned key_differs, unsigned brick_differs) {
        c.key_change |= (static_cast<std::uint64_t>(key_differs) << i) >> 1;
        c.brick_change |= (static_cast<std::uint64_t>(brick_differs) << i) >> 1;
    };
    // Eight positions at a time: t and p as t_of() and Sample compute them, the brick
    // keys in one gather, and where a brick is mixed the labels in another (32-bit
    // words at 2-byte steps: the low half is the voxel's label, and the map's spare
    // entry keeps the high half inside it).
    const __m256 step = _mm256_set1_ps(f.step), half = _mm256_set1_ps(0.5f);
    const auto [ox, oy, oz, dx, dy, dz] = lanes;
    const __m256i lane = _mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0), zero = _mm256_setzero_si256();
    const __m256i mixed = _mm256_set1_epi32(Frame::kBrickMixed);
    const __m256i brick_y = _mm256_set1_epi32(bdims.x),
                  brick_z = _mm256_set1_epi32(bdims.x * bdims.y);
    const int* keys = f.brick_key.data();
    const int* labels = reinterpret_cast<const int*>(ray.grid.labels);
    // Each lane's predecessor: the lane before it, and for lane 0 the last of the
    // previous group.
    const __m256i rotate = _mm256_set_epi32(6, 5, 4, 3, 2, 1, 0, 7);
    auto differs = [rotate](__m256i now, __m256i before) {
        const __m256i prior = _mm256_blend_epi32(_mm256_permutevar8x32_epi32(now, rotate),
                                                 _mm256_permutevar8x32_epi32(before, rotate), 1);
        return ~static_cast<unsigned>(
                   _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(now, prior)))) &
               0xffu;
    };
    __m256i key_before = zero, brick_before = zero;
    for (int i = 0; i < n; i += 8) {
        const __m256i index = _mm256_add_epi32(_mm256_set1_epi32(k + i), lane);
        const __m256 t = _mm256_mul_ps(_mm256_add_ps(_mm256_cvtepi32_ps(index), half), step);
        // The nearest voxel, clamped onto the grid (a rounding error at the box's faces).
        auto voxel = [&](__m256 o, __m256 d, int size) {
            const __m256 q = _mm256_add_ps(o, _mm256_mul_ps(t, d));
            const __m256i v = _mm256_cvttps_epi32(_mm256_add_ps(q, half));
            return _mm256_min_epi32(_mm256_max_epi32(v, zero), _mm256_set1_epi32(size - 1));
        };
        const __m256i x = voxel(ox, dx, dims.x), y = voxel(oy, dy, dims.y),
                      z = voxel(oz, dz, dims.z);
        const __m256i brick = _mm256_add_epi32(
            _mm256_add_epi32(_mm256_srli_epi32(x, kShift),
                             _mm256_mullo_epi32(_mm256_srli_epi32(y, kShift), brick_y)),
            _mm256_mullo_epi32(_mm256_srli_epi32(z, kShift), brick_z));
        __m256i key = _mm256_i32gather_epi32(keys, brick, 4);
        const __m256i is_mixed = _mm256_cmpeq_epi32(key, mixed);
        if (!_mm256_testz_si256(is_mixed, is_mixed)) {
            // The voxel's entry in the brick-by-brick object map.
            const __m256i low = _mm256_set1_epi32(RenderVolume::kBrick - 1);
            const __m256i local = _mm256_or_si256(
                _mm256_or_si256(_mm256_and_si256(x, low),
                                _mm256_slli_epi32(_mm256_and_si256(y, low), kShift)),
                _mm256_slli_epi32(_mm256_and_si256(z, low), 2 * kShift));
            const __m256i at = _mm256_or_si256(_mm256_slli_epi32(brick, 3 * kShift), local);
            const __m256i word = _mm256_mask_i32gather_epi32(zero, labels, at, is_mixed, 2);
            const __m256i object_key =
                _mm256_slli_epi32(_mm256_and_si256(word, _mm256_set1_epi32(0xffff)), 1);
            key = _mm256_blendv_epi8(key, object_key, is_mixed);
            if (!f.planes.empty()) {
                alignas(32) std::int32_t keys_of[8];
                _mm256_store_si256(reinterpret_cast<__m256i*>(keys_of), key);
                for (unsigned m =
                         static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(is_mixed)));
                     m; m &= m - 1) {
                    const int j = std::countr_zero(m);
                    keys_of[j] |= clipped_side(f, plane_at0, plane_slope,
                                               static_cast<std::uint16_t>(keys_of[j] >> 1),
                                               ray.t_of(k + i + j));
                }
                key = _mm256_load_si256(reinterpret_cast<const __m256i*>(keys_of));
            }
        }
        _mm256_store_si256(reinterpret_cast<__m256i*>(c.key + i), key);
        _mm256_store_si256(reinterpret_cast<__m256i*>(c.brick + i), brick);
        add_changes(i, differs(key, key_before), differs(brick, brick_before));
        key_before = key;
        brick_before = brick;
    }
}
#endif

}  // namespace FOVEA_VOLUME_ISA
}  // namespace fovea::instruments::volume::detail
