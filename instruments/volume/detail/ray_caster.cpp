// The rays of the two-level renderer (thesis section 2.3.2): front to back, each ray is
// cut into segments where the object label (or the clipped side of a plane) changes;
// a segment accumulates its local mode, and when it ends its representative is merged
// into the pixel by the global mode. A ray runs only between the first and last active
// brick it can meet (detail/ray_spans.h). Positions where nothing can show are jumped
// over, runs of one object and one side of every plane are sampled in one run of the
// segment's mode. How a ray finds those runs depends on the instruction set:
// - with AVX2 it classifies 64 positions at a time by the brick of each one's nearest
//   voxel (and in mixed bricks by its label), eight per gather, and samples the runs
//   between the changes, whatever bricks they cross;
// - without, it walks brick by brick (a DDA): a brick of one key is one run, and only
//   bricks of several objects look labels up, in bit masks or per sample.
// Bricks hold few samples where rays cross them near a corner; the classifier's cost is
// per position, the walk's per brick, and gathers make the first the cheaper one for
// scenes of many objects (in-process A/B on the bench's mixed scene: -5 to -13%; for
// one object, shaded DVR, MIP and unshaded DVR took 2-10% longer).

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include <glm/geometric.hpp>

#include "instruments/volume/detail/frame.h"
#include "instruments/volume/detail/grid.h"
#include "instruments/volume/detail/local_modes.h"
#include "instruments/volume/detail/ray_positions.h"

namespace fovea::instruments::volume::detail {
inline namespace FOVEA_VOLUME_ISA {

namespace {

struct Segment {
    const KeyStyles* styles = nullptr;
    std::uint16_t object = 0;
    Accumulator a, b;

    bool done() const {
        const bool da = a.done || !styles->a->active;
        return styles->b ? da && (b.done || !styles->b->active) : da;
    }
    void start(const KeyStyles* k, std::uint16_t obj) {
        styles = k;
        object = obj;
        if (!styles->active) return;  // done from the start, its representative is empty
        a = Accumulator{};
        if (styles->b) b = Accumulator{};
    }
    // A MIP segment whose maximum is already the brick's or more gains nothing from its
    // samples: each interpolates voxels of the brick and its apron, so none exceeds the
    // brick's maximum (and ties do not move the maximum either).
    bool mip_alone() const { return !styles->b && styles->a->mode == LocalMode::Mip; }
    bool cannot_grow(const RenderVolume::Brick& br) const {
        return mip_alone() && a.best >= br.max * (1.0f / 65535.0f);
    }
    // Samples [k, k_stop) until the segment is done; the number taken.
    int run(const RayContext& ray, int k, int k_stop) {
        if (!styles->b) {
            const CompiledStyle& s = *styles->a;
            switch (s.mode) {
                case LocalMode::Dvr:
                    return march<LocalMode::Dvr>(s, a, ray, k, k_stop, object);
                case LocalMode::Mip:
                    return march<LocalMode::Mip>(s, a, ray, k, k_stop, object);
                case LocalMode::LocalMip:
                    return march<LocalMode::LocalMip>(s, a, ray, k, k_stop, object);
                case LocalMode::Surface:
                    return march<LocalMode::Surface>(s, a, ray, k, k_stop, object);
                case LocalMode::Xray:
                    return march<LocalMode::Xray>(s, a, ray, k, k_stop, object);
                case LocalMode::Contour:
                    return march<LocalMode::Contour>(s, a, ray, k, k_stop, object);
            }
        }
        // On the way between two styles: both see every sample.
        const int k0 = k;
        while (k < k_stop && !done()) {
            Sample smp(ray, k++);
            if (styles->a->active && !a.done) accumulate_any(*styles->a, a, smp, ray, object);
            if (styles->b->active && !b.done) accumulate_any(*styles->b, b, smp, ray, object);
            // Surfaces compare with the previous sample of the same segment.
            const float v = smp.v >= 0.0f ? smp.v : 0.0f;
            if (!a.done) a.prev = v;
            if (!b.done) b.prev = v;
        }
        return k - k0;
    }
    Rgba finish(const RenderVolume& vol) const {
        Rgba ra = styles->a->active ? representative(*styles->a, a, vol) : Rgba{};
        if (!styles->b) return ra;
        const Rgba rb = styles->b->active ? representative(*styles->b, b, vol) : Rgba{};
        const float m = styles->mix;
        Rgba r;
        r.rgb = (1.0f - m) * ra.rgb + m * rb.rgb;
        r.a = (1.0f - m) * ra.a + m * rb.a;
        r.value = m < 0.5f ? ra.value : rb.value;
        r.rank = (1.0f - m) * ra.rank + m * rb.rank;
        return r;
    }
};

// What the rays of a frame share: the projection is orthographic, so every ray has
// one direction, and with it the brick steps of the DDA, the distance between two
// brick faces and the slope of each clipping plane's function along the ray.
struct ParallelRays {
    glm::vec3 dir;      // index space, per world unit
    glm::vec3 inv_dir;  // 1 / dir; 0 on an axis the rays are parallel to
    bool parallel[3];
    int step[3];       // brick index step per axis (0 when parallel)
    int stride[3];     // brick array step per axis
    float t_delta[3];  // world distance between two brick faces (1e30 when parallel)
    float plane_slope[32];

    ParallelRays(const Frame& f, glm::vec3 index_dir) : dir(index_dir) {
        const glm::ivec3 bdims = f.volume->brick_dims();
        const int strides[3] = {1, bdims.x, bdims.x * bdims.y};
        for (int a = 0; a < 3; ++a) {
            parallel[a] = std::abs(dir[a]) < 1e-12f;
            inv_dir[a] = parallel[a] ? 0.0f : 1.0f / dir[a];
            step[a] = parallel[a] ? 0 : dir[a] > 0.0f ? 1 : -1;
            stride[a] = step[a] * strides[a];
            t_delta[a] = parallel[a] ? 1e30f : RenderVolume::kBrick * std::abs(inv_dir[a]);
        }
        for (std::size_t p = 0; p < f.planes.size(); ++p)
            plane_slope[p] = glm::dot(f.planes[p].normal, dir);
    }

    // The ray parameter range from `o` inside the box [lo, hi] (index space).
    bool clip_to_box(glm::vec3 o, glm::vec3 lo, glm::vec3 hi, float& t0, float& t1) const {
        t0 = -1e30f, t1 = 1e30f;
        for (int a = 0; a < 3; ++a) {
            if (parallel[a]) {
                if (o[a] < lo[a] || o[a] > hi[a]) return false;
                continue;
            }
            float ta = (lo[a] - o[a]) * inv_dir[a], tb = (hi[a] - o[a]) * inv_dir[a];
            if (ta > tb) std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
        }
        return t1 > t0;
    }
};

// One pixel's ray: its segments merged by the global mode.
class Caster {
  public:
    Caster(const Frame& f, const ParallelRays& rays, const RayContext& ray, Rgba& out,
           RenderStats& stats)
        : f_(f), vol_(*f.volume), rays_(rays), ray_(ray), out_(out), stats_(stats) {
#if defined(__AVX2__)
        lanes_ = RayLanes(ray);
#elif defined(__SSE2__)
        lanes_ = {_mm_set1_ps(ray.origin.x), _mm_set1_ps(ray.origin.y), _mm_set1_ps(ray.origin.z),
                  _mm_set1_ps(ray.dir.x),    _mm_set1_ps(ray.dir.y),    _mm_set1_ps(ray.dir.z)};
#endif
    }

    void cast(float a0, float a1) {
        const float dt = f_.step;
        // Per-ray plane functions s(t) = c0 + c1 t; clipped where s > 0.
        for (std::size_t p = 0; p < f_.planes.size(); ++p)
            plane_at0_[p] = glm::dot(f_.planes[p].normal, ray_.origin) - f_.planes[p].offset;
        // The samples t_k < min(t_back, a1) from the first at or after a0.
        int k = std::max(ceil_int(a0 / dt - 0.5f), 0);
        const float last = std::min(ray_.t_back, a1);
        int k_end = std::max(floor_int(last / dt - 0.5f), k);
        while (k_end > k && !(ray_.t_of(k_end - 1) < last)) --k_end;
        while (ray_.t_of(k_end) < last) ++k_end;
#if defined(__AVX2__)
        Chunk chunk;
        for (; k < k_end; k += kChunk) {
            const int n = std::min(kChunk, k_end - k);
            classify_positions(f_, ray_, lanes_, plane_at0_, rays_.plane_slope, k, n, chunk);
            if (march(chunk, k, n)) return;
        }
#else
        if (k < k_end && walk_bricks(k, k_end)) return;
#endif
        end_segment();
    }

  private:
    const Frame& f_;
    const RenderVolume& vol_;
    const ParallelRays& rays_;
    const RayContext& ray_;
    Rgba& out_;
    RenderStats& stats_;
    Segment seg_;
    int key_ = -1;
    bool have_value_ = false;
    float plane_at0_[32];
    // The ray's origin and direction in every lane, once per ray rather than once per
    // chunk (AVX2) or masked brick.
#if defined(__AVX2__)
    RayLanes lanes_;
#elif defined(__SSE2__)
    struct Lanes {
        __m128 ox, oy, oz, dx, dy, dz;
    } lanes_;
#endif

    // Whether position t of the ray is on the clipped side of a plane that applies to
    // `object` (1) or not (0).
    int clipped(std::uint16_t object, float t) const {
        return clipped_side(f_, plane_at0_, rays_.plane_slope, object, t);
    }
#if defined(__AVX2__)
    // The runs of one key in the classified positions [k, k + n): inactive ones jumped
    // over (the segment goes on only through its own object: MIP, x-ray and local MIP
    // must not be split), the others sampled as a whole; true when the ray ends.
    bool march(const Chunk& c, int k, int n) {
        for (int i = 0; i < n;) {
            const int len = run_length(c.key_change, i, n);
            const std::int32_t key = c.key[i];
            if (Frame::inactive(key)) {
                if (key_ >= 0 && key != Frame::inactive_of(seg_.object)) end_segment();
                stats_.positions_skipped += static_cast<std::uint64_t>(len);
            } else {
                stats_.steps += static_cast<std::uint64_t>(len);
                if (key != key_) begin(key, static_cast<std::uint16_t>(key >> 1));
                if (seg_.mip_alone() ? march_mip(c, k, i, i + len)
                                     : !seg_.done() && sample(k + i, k + i + len))
                    return true;
            }
            i += len;
        }
        return false;
    }
    // A MIP segment's run [i, end) brick by brick, skipping the bricks that cannot
    // raise its maximum (Segment::cannot_grow).
    bool march_mip(const Chunk& c, int k, int i, int end) {
        while (i < end && !seg_.done()) {
            const int len = run_length(c.brick_change, i, end);
            if (seg_.cannot_grow(vol_.bricks()[static_cast<std::size_t>(c.brick[i])]))
                stats_.positions_skipped += static_cast<std::uint64_t>(len);
            else if (sample(k + i, k + i + len))
                return true;
            i += len;
        }
        return false;
    }
#else
    struct BrickLabels {
        const RenderVolume::LabelMask* planes = nullptr;  // one, or two with three or four objects
        int count = 0;
        const std::uint16_t* objects = nullptr;      // count of them, in label plane order
        glm::ivec3 corner{0};                        // voxel index of the brick's first voxel
        const RenderVolume::Brick* brick = nullptr;  // its value range
    };

    // Samples [k, k_end) brick by brick; true when the ray ends there.
    bool walk_bricks(int k, int k_end) {
        // A 3D DDA over the brick faces (Amanatides and Woo), from the brick of the
        // first sample's nearest voxel; a brick owns the samples between its faces.
        const glm::ivec3 n = vol_.dims(), bdims = vol_.brick_dims();
        const float dt = f_.step;
        const glm::vec3 p = ray_.origin + ray_.t_of(k) * ray_.dir;
        int b[3];
        float t_next[3];
        for (int a = 0; a < 3; ++a) {
            // p lies in the box, so p + 0.5 is in [0, n]: truncation needs only the upper bound.
            b[a] = std::min(static_cast<int>(p[a] + 0.5f), n[a] - 1) / RenderVolume::kBrick;
            const float face =
                static_cast<float>((b[a] + (rays_.step[a] > 0)) * RenderVolume::kBrick) - 0.5f;
            t_next[a] = rays_.parallel[a] ? 1e30f : (face - ray_.origin[a]) * rays_.inv_dir[a];
        }
        int brick = (b[2] * bdims.y + b[1]) * bdims.x + b[0];
        const float inv_dt = 1.0f / dt;
        for (;;) {
            // The nearest face (ties: x, then y, then z). A flag per axis keeps b and
            // t_next in registers; indexing them with the crossed axis made every step
            // slower (measured), and so did choosing the axis by arithmetic.
            const bool cross_x = t_next[0] <= t_next[1] && t_next[0] <= t_next[2];
            const bool cross_y = !cross_x && t_next[1] <= t_next[2];
            const bool cross_z = !cross_x && !cross_y;
            const float t_exit = std::min(t_next[0], std::min(t_next[1], t_next[2]));
            // The first sample at or beyond the exit face belongs to the next brick.
            const float exit_k = std::min(t_exit * inv_dt - 0.5f, static_cast<float>(k_end));
            const int k_exit = std::max(ceil_int(exit_k), k);
            if (k_exit > k && march_brick(brick, b, k, k_exit)) return true;
            k = k_exit;
            if (k >= k_end) break;
            b[0] += cross_x ? rays_.step[0] : 0;
            b[1] += cross_y ? rays_.step[1] : 0;
            b[2] += cross_z ? rays_.step[2] : 0;
            // Leaving the grid is a rounding error at the end of the box.
            if (static_cast<unsigned>(b[0]) >= static_cast<unsigned>(bdims.x) ||
                static_cast<unsigned>(b[1]) >= static_cast<unsigned>(bdims.y) ||
                static_cast<unsigned>(b[2]) >= static_cast<unsigned>(bdims.z))
                break;
            brick += cross_x ? rays_.stride[0] : cross_y ? rays_.stride[1] : rays_.stride[2];
            t_next[0] += cross_x ? rays_.t_delta[0] : 0.0f;
            t_next[1] += cross_y ? rays_.t_delta[1] : 0.0f;
            t_next[2] += cross_z ? rays_.t_delta[2] : 0.0f;
        }
        return false;
    }
    // Samples [k, k_exit) of `brick`; true when the ray ends there.
    bool march_brick(int brick, const int (&at)[3], int k, int k_exit) {
        const std::int32_t brick_key = f_.brick_key[static_cast<std::size_t>(brick)];
        if (Frame::inactive(brick_key)) {
            // Nothing here can show. The segment goes on only if the brick holds nothing
            // but its object (MIP, x-ray and local MIP must not be split); otherwise the
            // ray may have left the object.
            if (key_ >= 0 && brick_key != Frame::inactive_of(seg_.object)) end_segment();
            stats_.positions_skipped += static_cast<std::uint64_t>(k_exit - k);
            return false;
        }
        stats_.steps += static_cast<std::uint64_t>(k_exit - k);
        if (brick_key >= 0) {
            // One object, one side of every plane: a run of the segment's mode.
            if (brick_key != key_) begin(brick_key, static_cast<std::uint16_t>(brick_key >> 1));
            if (seg_.cannot_grow(vol_.bricks()[static_cast<std::size_t>(brick)])) {
                stats_.positions_skipped += static_cast<std::uint64_t>(k_exit - k);
                return false;
            }
            return !seg_.done() && sample(k, k_exit);
        }
        // Labels differ inside: the runs of one key, each sampled as a whole.
        const BrickLabels labels = brick_labels(brick, at);
        if (labels.planes) {
            for (; k < k_exit; k += 64) {
                const int k_stop = std::min(k_exit, k + 64);
                if (labels.count == 2 ? march_masked<1>(labels, k, k_stop)
                                      : march_masked<2>(labels, k, k_stop))
                    return true;
            }
            return false;
        }
        return march_by_sample(k, k_exit);
    }
    // Samples [k, k_stop) (at most 64) of a brick of two to four objects: the object
    // place and the clipped side of every sample as bit masks first, without a branch
    // per sample, then the runs between their changes. False (nothing taken) when a
    // sample's nearest voxel lies outside the brick (a rounding error at a face): the
    // caller looks up labels one by one.
    template <int kPlanes>
    bool march_masked(const BrickLabels& labels, int k, int k_stop) {
        const int n = k_stop - k;
        std::uint64_t place[2] = {0, 0};  // bit i of plane p: bit p of sample k + i's place
        unsigned outside = 0;
        constexpr unsigned kB = RenderVolume::kBrick;
        auto look_up = [&](unsigned bit, int i) {
            for (int p = 0; p < kPlanes; ++p)
                place[p] |= (labels.planes[p][bit >> 6] >> (bit & 63) & 1u) << (i & 63);
        };
#if defined(__SSE2__)
        // Four samples at a time: their positions and nearest voxels in SSE2 (the same
        // operations as t_of() and the scalar loop, so the same voxels), then four bit
        // look-ups. Lanes past the run are computed and dropped.
        const __m128 step = _mm_set1_ps(f_.step), half = _mm_set1_ps(0.5f);
        const auto [ox, oy, oz, dx, dy, dz] = lanes_;
        const __m128i cx = _mm_set1_epi32(labels.corner.x), cy = _mm_set1_epi32(labels.corner.y),
                      cz = _mm_set1_epi32(labels.corner.z);
        const __m128i lane = _mm_set_epi32(3, 2, 1, 0), end = _mm_set1_epi32(k_stop);
        __m128i out = _mm_setzero_si128();
        for (int i = 0; i < n; i += 4) {
            const __m128i index = _mm_add_epi32(_mm_set1_epi32(k + i), lane);
            const __m128 t = _mm_mul_ps(_mm_add_ps(_mm_cvtepi32_ps(index), half), step);
            auto voxel = [&](__m128 o, __m128 d, __m128i c) {
                const __m128 p = _mm_add_ps(o, _mm_mul_ps(t, d));
                return _mm_sub_epi32(_mm_cvttps_epi32(_mm_add_ps(p, half)), c);
            };
            const __m128i x = voxel(ox, dx, cx), y = voxel(oy, dy, cy), z = voxel(oz, dz, cz);
            const __m128i in_run = _mm_cmplt_epi32(index, end);
            out = _mm_or_si128(out, _mm_and_si128(_mm_or_si128(_mm_or_si128(x, y), z), in_run));
            constexpr int kShift = std::countr_zero(kB);
            const __m128i bit =
                _mm_and_si128(_mm_add_epi32(_mm_add_epi32(x, _mm_slli_epi32(y, kShift)),
                                            _mm_slli_epi32(z, 2 * kShift)),
                              _mm_set1_epi32(kB * kB * kB - 1));
            alignas(16) std::uint32_t bits[4];
            _mm_store_si128(reinterpret_cast<__m128i*>(bits), bit);
            for (int j = 0; j < 4; ++j) look_up(bits[j], i + j);
        }
        alignas(16) std::uint32_t lanes[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(lanes), out);
        outside = (lanes[0] | lanes[1] | lanes[2] | lanes[3]) & ~(kB - 1);
        if (n < 64)
            for (std::uint64_t& p : place) p &= (std::uint64_t{1} << n) - 1;
#else
        for (int i = 0; i < n; ++i) {
            const glm::vec3 p = ray_.origin + ray_.t_of(k + i) * ray_.dir;
            const glm::ivec3 v = glm::ivec3(p + 0.5f) - labels.corner;
            const unsigned x = static_cast<unsigned>(v.x), y = static_cast<unsigned>(v.y),
                           z = static_cast<unsigned>(v.z);
            outside |= (x | y | z) & ~(kB - 1);
            look_up((x + kB * (y + kB * z)) & (kB * kB * kB - 1), i);
        }
#endif
        if (outside) return march_by_sample(k, k_stop);
        // Bit i: sample k + i is on the clipped side of a plane that applies to its object.
        std::uint64_t clipped = 0;
        std::uint32_t any_planes = 0;
        if (!f_.planes.empty())
            for (int o = 0; o < labels.count; ++o)
                any_planes |= f_.object_planes[labels.objects[o]];
        if (any_planes) {
            std::uint64_t clipped_as[RenderVolume::kMaxMaskedObjects] = {};
            for (std::size_t pl = 0; pl < f_.planes.size(); ++pl) {
                if (!(any_planes >> pl & 1u)) continue;
                std::uint64_t side = 0;
                for (int i = 0; i < n; ++i)
                    side |= static_cast<std::uint64_t>(
                                plane_at0_[pl] + rays_.plane_slope[pl] * ray_.t_of(k + i) > 0.0f)
                            << i;
                for (int o = 0; o < labels.count; ++o)
                    if (f_.object_planes[labels.objects[o]] >> pl & 1u) clipped_as[o] |= side;
            }
            for (int o = 0; o < labels.count; ++o) {
                const std::uint64_t is_o =
                    (o & 1 ? place[0] : ~place[0]) & (o & 2 ? place[1] : ~place[1]);
                clipped |= is_o & clipped_as[o];
            }
        }
        // Bit i: sample k + i + 1 has another key than sample k + i.
        std::uint64_t change = clipped ^ (clipped >> 1);
        for (int p = 0; p < kPlanes; ++p) change |= place[p] ^ (place[p] >> 1);
        for (int i = 0; i < n;) {
            const std::uint64_t rest = change >> i;
            // (The top bit stands in for "no change left": then the rest of the chunk.)
            const int len = std::min(std::countr_zero(rest | std::uint64_t{1} << 63) + 1, n - i);
            unsigned at = 0;
            for (int p = 0; p < kPlanes; ++p) at |= static_cast<unsigned>(place[p] >> i & 1u) << p;
            const int key = labels.objects[at] * 2 + static_cast<int>(clipped >> i & 1u);
            if (key != key_) begin(key, static_cast<std::uint16_t>(key >> 1));
            // Every sample here is the brick's, so a MIP segment at its maximum gains nothing.
            if (!seg_.done() && !seg_.cannot_grow(*labels.brick) && sample(k + i, k + i + len))
                return true;
            i += len;
        }
        return false;
    }
    // Samples [k, k_stop) with each one's key looked up in the object map on its own
    // (bricks of more than four objects, and the rare masked run that reaches past its
    // brick by a rounding error at a face).
    bool march_by_sample(int k, int k_stop) {
        int key = key_at(k);
        while (k < k_stop) {
            int k_run = k + 1, next = -1;
            while (k_run < k_stop && (next = key_at(k_run)) == key) ++k_run;
            if (key != key_) begin(key, static_cast<std::uint16_t>(key >> 1));
            if (!seg_.done() && sample(k, k_run)) return true;
            k = k_run;
            key = next;
        }
        return false;
    }
    // A mixed brick's label planes, if it has them.
    BrickLabels brick_labels(int brick, const int (&at)[3]) const {
        const RenderVolume::Brick& br = vol_.bricks()[static_cast<std::size_t>(brick)];
        if (br.labels == RenderVolume::kNoLabelMask) return {};
        return {&vol_.label_masks()[br.labels], br.count, &vol_.brick_objects()[br.first],
                glm::ivec3(at[0], at[1], at[2]) * RenderVolume::kBrick, &br};
    }
    // The key (object * 2 + clipped) of sample k, from its nearest voxel in the grid.
    int key_at(int k) const {
        const float t = ray_.t_of(k);
        const std::uint16_t obj = ray_.grid.nearest_label(ray_.origin + t * ray_.dir);
        return obj * 2 + clipped(obj, t);
    }
#endif
    void merge(const Rgba& r) {
        if (f_.global == GlobalMode::Dvr) {
            if (f_.value_image && !have_value_ && r.a > 0.004f) {
                out_.value = r.value;  // the front-most visible segment
                have_value_ = true;
            }
            out_.rgb += (1.0f - out_.a) * r.rgb;
            out_.a += (1.0f - out_.a) * r.a;
        } else if (r.rank > out_.rank) {
            out_ = r;  // MIP of MIP: the strongest representative wins, in its object's colour
        }
    }
    void end_segment() {
        // A hidden segment's empty representative would change nothing.
        if (key_ >= 0 && seg_.styles->active) merge(seg_.finish(vol_));
        key_ = -1;
    }
    void begin(int key, std::uint16_t object) {
        end_segment();
        key_ = key;
        seg_.start(&f_.keys[static_cast<std::size_t>(key)], object);
    }
    // Samples [k, k_stop) into the open segment; true when that ends the ray (early ray
    // termination: the segment is done and makes the pixel opaque, nothing behind shows).
    bool sample(int k, int k_stop) {
        stats_.samples += static_cast<std::uint64_t>(seg_.run(ray_, k, k_stop));
        if (f_.global != GlobalMode::Dvr || !seg_.done()) return false;
        const Rgba r = seg_.finish(vol_);
        if (out_.a + (1.0f - out_.a) * r.a <= 0.995f) return false;
        merge(r);
        key_ = -1;
        ++stats_.rays_terminated;
        return true;
    }
};

// A pixel's bytes: its straight RGBA over the background (straight in the scene,
// premultiplied out).
void store_pixel(const Frame& f, const Rgba& r, std::uint8_t* dst) {
    for (int c = 0; c < 3; ++c) {
        const float bg = f.background[c] * f.background.a;
        dst[c] = static_cast<std::uint8_t>(
            std::clamp(r.rgb[c] + (1.0f - r.a) * bg, 0.0f, 1.0f) * 255.0f + 0.5f);
    }
    const float a = r.a + (1.0f - r.a) * f.background.a;
    dst[3] = static_cast<std::uint8_t>(std::clamp(a, 0.0f, 1.0f) * 255.0f + 0.5f);
}

}  // namespace

void render_tile(const Frame& f, int x0, int y0, int x1, int y1, Image& out, RenderStats& stats) {
    const RenderVolume& vol = *f.volume;
    const Grid grid(vol);
    const View& v = f.view;
    const glm::vec3 inv_spacing = 1.0f / vol.spacing();
    const glm::vec3 box_hi = glm::vec3(vol.dims()) - 0.5f;
    const ParallelRays rays(f, v.forward * inv_spacing);
    RenderStats tile_stats;
    const float none = std::numeric_limits<float>::infinity();
    std::uint8_t background[4];  // a pixel whose ray meets nothing
    store_pixel(f, Rgba{}, background);
    for (int py = y0; py < y1; ++py)
        for (int px = x0; px < x1;) {
            // Rays start at the volume box and sample only where the active bricks are.
            const int block_end = std::min(x1, (px / RaySpans::kBlock + 1) * RaySpans::kBlock);
            const RaySpans::Span span =
                f.use_spans ? f.ray_spans.at(px, py) : RaySpans::Span{-none, none};
            if (!(span.enter < span.exit)) {
                // No ray of the block can meet an active brick (the value image stays NaN).
                for (; px < block_end; ++px)
                    std::copy_n(background, 4,
                                &out.rgba[(static_cast<std::size_t>(py) * out.width + px) * 4]);
                continue;
            }
            for (; px < block_end; ++px) {
                Rgba r;
                const float x =
                    (static_cast<float>(px) + 0.5f - 0.5f * static_cast<float>(v.width)) *
                    v.pixel_size;
                const float y =
                    (0.5f * static_cast<float>(v.height) - static_cast<float>(py) - 0.5f) *
                    v.pixel_size;
                const glm::vec3 start_world =
                    v.centre + x * v.right + y * v.up - v.forward * f.diagonal;
                const glm::vec3 start = start_world * inv_spacing - 0.5f;
                float t0, t1, a0, a1;
                const bool meets_active =
                    rays.clip_to_box(start, f.active_lo, f.active_hi, a0, a1) &&
                    (a0 = std::max(a0, span.enter)) < (a1 = std::min(a1, span.exit));
                if (meets_active && rays.clip_to_box(start, glm::vec3(-0.5f), box_hi, t0, t1)) {
                    const RayContext ray{f,        grid,    start + t0 * rays.dir,
                                         rays.dir, t1 - t0, 1.0f / std::max(t1 - t0, 1e-6f)};
                    Caster(f, rays, ray, r, tile_stats).cast(a0 - t0, a1 - t0);
                }
                const std::size_t at = static_cast<std::size_t>(py) * out.width + px;
                if (f.value_image) out.value[at] = r.value;
                store_pixel(f, r, &out.rgba[at * 4]);
            }
        }
    stats.steps += tile_stats.steps;
    stats.samples += tile_stats.samples;
    stats.positions_skipped += tile_stats.positions_skipped;
    stats.rays_terminated += tile_stats.rays_terminated;
}

}  // namespace FOVEA_VOLUME_ISA
}  // namespace fovea::instruments::volume::detail
