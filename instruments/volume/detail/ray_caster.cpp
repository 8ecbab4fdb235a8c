// The rays of the two-level renderer (thesis section 2.3.2): front to back, each ray is
// cut into segments where the object label (or the clipped side of a plane) changes;
// a segment accumulates its local mode, and when it ends its representative is merged
// into the pixel by the global mode. Samples are trilinear in value and gradient;
// labels are nearest-neighbour (an object map has no in-between values).

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "instruments/volume/detail/frame.h"

namespace fovea::volume::detail {

namespace {

struct Grid {
    const std::uint16_t* value;
    const std::uint16_t* label;
    const std::int8_t* grad;
    int nx, ny, nz;
    std::size_t sy, sz;  // strides of j and k

    // Trilinear weights of p (index space, clamped into the grid).
    struct Cell {
        std::size_t base;
        float fx, fy, fz;
    };
    Cell cell(glm::vec3 p) const {
        const float x = std::clamp(p.x, 0.0f, static_cast<float>(nx - 1));
        const float y = std::clamp(p.y, 0.0f, static_cast<float>(ny - 1));
        const float z = std::clamp(p.z, 0.0f, static_cast<float>(nz - 1));
        const int i = std::min(static_cast<int>(x), nx - 2), j = std::min(static_cast<int>(y), ny - 2),
                  k = std::min(static_cast<int>(z), nz - 2);
        return {static_cast<std::size_t>(i) + j * sy + k * sz, x - static_cast<float>(i), y - static_cast<float>(j),
                z - static_cast<float>(k)};
    }
    float value_at(const Cell& c) const {
        const std::uint16_t* v = value + c.base;
        const float c00 = v[0] + (v[1] - v[0]) * c.fx, c10 = v[sy] + (v[sy + 1] - v[sy]) * c.fx;
        const float c01 = v[sz] + (v[sz + 1] - v[sz]) * c.fx, c11 = v[sz + sy] + (v[sz + sy + 1] - v[sz + sy]) * c.fx;
        const float c0 = c00 + (c10 - c00) * c.fy, c1 = c01 + (c11 - c01) * c.fy;
        return (c0 + (c1 - c0) * c.fz) * (1.0f / 65535.0f);
    }
    // Interpolated quantised gradient, in fractions of the largest gradient.
    glm::vec3 gradient_at(const Cell& c) const {
        glm::vec3 g(0.0f);
        const std::size_t offs[8] = {0, 1, sy, sy + 1, sz, sz + 1, sz + sy, sz + sy + 1};
        const float wx[2] = {1 - c.fx, c.fx}, wy[2] = {1 - c.fy, c.fy}, wz[2] = {1 - c.fz, c.fz};
        for (int n = 0; n < 8; ++n) {
            const std::int8_t* q = grad + (c.base + offs[n]) * 4;
            g += (wx[n & 1] * wy[(n >> 1) & 1] * wz[n >> 2]) * glm::vec3(q[0], q[1], q[2]);
        }
        return g * (1.0f / 127.0f);
    }
    // Trilinear indicator of `object` (1 inside its voxels), for label surfaces.
    float mask_at(glm::vec3 p, std::uint16_t object) const {
        const Cell c = cell(p);
        const std::size_t offs[8] = {0, 1, sy, sy + 1, sz, sz + 1, sz + sy, sz + sy + 1};
        const float wx[2] = {1 - c.fx, c.fx}, wy[2] = {1 - c.fy, c.fy}, wz[2] = {1 - c.fz, c.fz};
        float m = 0.0f;
        for (int n = 0; n < 8; ++n)
            if (label[c.base + offs[n]] == object) m += wx[n & 1] * wy[(n >> 1) & 1] * wz[n >> 2];
        return m;
    }
    glm::vec3 mask_gradient(glm::vec3 p, std::uint16_t object) const {
        return glm::vec3(mask_at(p + glm::vec3(1, 0, 0), object) - mask_at(p - glm::vec3(1, 0, 0), object),
                         mask_at(p + glm::vec3(0, 1, 0), object) - mask_at(p - glm::vec3(0, 1, 0), object),
                         mask_at(p + glm::vec3(0, 0, 1), object) - mask_at(p - glm::vec3(0, 0, 1), object));
    }
};

struct Rgba {
    glm::vec3 rgb{0.0f};  // premultiplied
    float a = 0.0f;
    float value = std::nanf("");
    float rank = 0.0f;  // what MIP of MIP compares: the data maximum for MIP modes, else alpha
};

float ipow(float x, int n) {
    float r = 1.0f;
    while (n) {
        if (n & 1) r *= x;
        x *= x;
        n >>= 1;
    }
    return r;
}

// Everything a sample offers, computed lazily and shared by the styles of a segment.
struct Sample {
    const Grid& grid;
    glm::vec3 p;        // index space
    float t;            // world distance along the ray
    float depth;        // 0 at the front of the box, 1 at the back
    Grid::Cell cell;
    float v = -1.0f;
    bool has_gradient = false;
    glm::vec3 g{0.0f};  // in index space scaled to world (fractions of the largest gradient)
    float value() {
        if (v < 0.0f) v = grid.value_at(cell);
        return v;
    }
    const glm::vec3& gradient() {
        if (!has_gradient) {
            g = grid.gradient_at(cell);
            has_gradient = true;
        }
        return g;
    }
};

// The accumulation of one local mode along one segment.
struct Accumulator {
    Rgba sum;               // DVR and blended contours
    float best = -1.0f;     // MIP, local MIP, contour maxima
    float best_raw = 0.0f;  // value at the maximum
    float level = 0.0f;     // level lines
    float integral = 0.0f;  // x-ray, in normalised value * world length
    float prev = -1.0f;     // previous sample value in this segment (surface, local MIP)
    bool done = false;
    bool hit = false;
    glm::vec3 hit_rgb{0.0f};
    float hit_value = 0.0f;
};

struct RayContext {
    const Frame& f;
    const Grid& grid;
    glm::vec3 origin, dir;  // index space; dir per world unit
    glm::vec3 forward;      // world
    float t_front, t_back;
};

glm::vec3 shade(const CompiledStyle& s, const Frame& f, glm::vec3 normal_world, glm::vec3 base) {
    const float len = glm::length(normal_world);
    if (len < 1e-6f) return base * (s.ambient + s.diffuse);
    glm::vec3 n = normal_world / len;
    if (glm::dot(n, -f.view.forward) < 0.0f) n = -n;  // face the viewer (two-sided)
    const float diff = std::max(glm::dot(n, f.light), 0.0f);
    const float spec = s.specular > 0.0f ? std::pow(std::max(glm::dot(n, f.half), 0.0f), s.shininess) : 0.0f;
    return glm::min(base * (s.ambient + s.diffuse * diff) + glm::vec3(s.specular * spec), glm::vec3(1.0f));
}

// Gradients are stored per index step; world direction = component / spacing is already
// applied at build time, so index-space gradients are world gradients.
void accumulate(const CompiledStyle& s, Accumulator& acc, Sample& smp, const RayContext& ray, std::uint16_t object) {
    switch (s.mode) {
        case LocalMode::Dvr: {
            const float v = smp.value();
            const float a = s.alpha[static_cast<std::size_t>(v * (kLutSize - 1) + 0.5f)];
            if (a <= 0.0f) return;
            const glm::vec3 c = s.shaded ? shade(s, ray.f, smp.gradient(), s.colour) : s.colour;
            const float w = (1.0f - acc.sum.a) * a;
            acc.sum.rgb += w * c;
            acc.sum.a += w;
            if (acc.sum.a > 0.995f) acc.done = true;
            return;
        }
        case LocalMode::Mip: {
            const float v = smp.value();
            if (v > acc.best) acc.best = v;
            if (acc.best >= s.saturation) acc.done = true;  // nothing in this object is larger
            return;
        }
        case LocalMode::LocalMip: {
            const float v = smp.value();
            // The first local maximum above the threshold (thesis Fig. 3.3).
            if (v >= acc.best) acc.best = v;
            else if (acc.best >= s.lmip_threshold) acc.done = true;
            return;
        }
        case LocalMode::Xray: acc.integral += smp.value() * ray.f.step; return;
        case LocalMode::Surface: {
            glm::vec3 hit_p = smp.p;
            glm::vec3 normal;
            float hit_v;
            if (s.label_surface) {
                // The label boundary: refine between the previous sample (outside) and
                // this one by bisection on the object's trilinear indicator.
                if (smp.t - ray.f.step >= ray.t_front) {
                    float lo = smp.t - ray.f.step, hi = smp.t;
                    for (int it = 0; it < 5; ++it) {
                        const float mid = 0.5f * (lo + hi);
                        if (ray.grid.mask_at(ray.origin + mid * ray.dir, object) >= 0.5f) hi = mid;
                        else lo = mid;
                    }
                    hit_p = ray.origin + hi * ray.dir;
                }
                const glm::vec3 g = ray.grid.gradient_at(ray.grid.cell(hit_p));
                // The data gradient gives smooth normals where the boundary is an edge in
                // the data; elsewhere the label map's own gradient.
                normal = glm::length(g) > 0.08f ? -g : -ray.grid.mask_gradient(hit_p, object);
                hit_v = smp.value();
            } else {
                const float v = smp.value();
                if (v < s.iso) {
                    acc.prev = v;
                    return;
                }
                if (acc.prev >= 0.0f && v > acc.prev) {
                    const float back = (v - s.iso) / (v - acc.prev);  // linear refinement
                    hit_p = smp.p - back * ray.f.step * ray.dir;
                }
                normal = -ray.grid.gradient_at(ray.grid.cell(hit_p));
                hit_v = s.iso;
            }
            acc.hit_rgb = shade(s, ray.f, normal, s.colour);
            acc.hit_value = hit_v;
            acc.hit = true;
            acc.done = true;
            return;
        }
        case LocalMode::Contour: {
            const glm::vec3& g = smp.gradient();
            const float mag = glm::length(g);
            const float gw = s.gradient_window(mag);
            float level = 0.0f;
            if (s.level_lines > 0) {
                const int idx = static_cast<int>(smp.p[s.level_axis] + 0.5f);
                if (idx % s.level_lines == 0) level = gw;
            }
            acc.level = std::max(acc.level, level);
            if (gw <= 0.0f) {
                if (s.contour == ContourVariant::LocalMip && acc.best >= s.lmip_threshold) acc.done = true;
                acc.prev = 0.0f;
                return;
            }
            // Formula 3.2: I = g(|grad|) * (1 - |n . V|)^n.
            const float cosv = std::abs(glm::dot(g, ray.forward)) / mag;
            float intensity = gw * ipow(1.0f - std::min(cosv, 1.0f), s.exponent);
            switch (s.contour) {
                case ContourVariant::Mip: acc.best = std::max(acc.best, intensity); break;
                case ContourVariant::DepthCued:
                    intensity *= 1.0f - s.depth_cue * smp.depth;
                    acc.best = std::max(acc.best, intensity);
                    break;
                case ContourVariant::LocalMip:
                    if (intensity >= acc.best) acc.best = intensity;
                    else if (acc.best >= s.lmip_threshold) acc.done = true;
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
            return;
        }
    }
}

Rgba representative(const CompiledStyle& s, const Accumulator& acc, const RenderVolume& vol) {
    Rgba r;
    switch (s.mode) {
        case LocalMode::Dvr:
            r = acc.sum;
            r.value = acc.sum.a;
            break;
        case LocalMode::Mip:
        case LocalMode::LocalMip: {
            if (acc.best < 0.0f) break;
            const float t = s.window(acc.best);
            r.rgb = s.colour * t;
            r.a = t;
            r.value = vol.to_value(acc.best);
            break;
        }
        case LocalMode::Xray: {
            const float range = vol.value_max() - vol.value_min();
            const float t = 1.0f - std::exp(-s.xray_k * acc.integral * range);
            r.rgb = s.colour * t;
            r.a = t;
            r.value = acc.integral * range;  // value above the minimum, integrated over mm
            break;
        }
        case LocalMode::Surface:
            if (acc.hit) {
                r.rgb = acc.hit_rgb;
                r.a = 1.0f;
                r.value = vol.to_value(acc.hit_value);
            }
            break;
        case LocalMode::Contour: {
            if (s.contour == ContourVariant::AlphaBlended) {
                r = acc.sum;
            } else {
                const float i = std::max(acc.best, 0.0f);
                r.rgb = s.colour * i;
                r.a = i;
            }
            r.rgb += s.level_colour * acc.level;
            r.a = std::min(1.0f, std::max(r.a, acc.level));
            r.value = r.a;
            break;
        }
    }
    r.rgb *= s.opacity;  // object-wide opacity (alpha_global, section 2.3.4)
    r.a *= s.opacity;
    // MIP of MIP (section 2.3.2) compares the objects' maxima in data values, so that
    // each object's own window changes its look but not which object wins.
    r.rank = (s.mode == LocalMode::Mip || s.mode == LocalMode::LocalMip) && acc.best >= 0.0f ? acc.best * (r.a > 0.0f)
                                                                                            : r.a;
    return r;
}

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
        a = Accumulator{};
        b = Accumulator{};
    }
    void add(Sample& smp, const RayContext& ray) {
        if (styles->a->active && !a.done) accumulate(*styles->a, a, smp, ray, object);
        if (styles->b && styles->b->active && !b.done) accumulate(*styles->b, b, smp, ray, object);
        // Surfaces and local MIP compare with the previous sample of the same segment.
        const float v = smp.v >= 0.0f ? smp.v : 0.0f;
        if (!a.done) a.prev = v;
        if (!b.done) b.prev = v;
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

// Ray parameter range inside the box [lo, hi] (index space).
bool clip_to_box(glm::vec3 o, glm::vec3 d, glm::vec3 box_lo, glm::vec3 box_hi, float& t0, float& t1) {
    t0 = -1e30f, t1 = 1e30f;
    for (int a = 0; a < 3; ++a) {
        const float lo = box_lo[a], hi = box_hi[a];
        if (std::abs(d[a]) < 1e-12f) {
            if (o[a] < lo || o[a] > hi) return false;
            continue;
        }
        float ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    return t1 > t0;
}

void cast(const Frame& f, const Grid& grid, int px, int py, Rgba& out, RenderStats& stats) {
    const View& v = f.view;
    const RenderVolume& vol = *f.volume;
    const glm::vec3 spacing = vol.spacing();
    const float x = (static_cast<float>(px) + 0.5f - 0.5f * static_cast<float>(v.width)) * v.pixel_size;
    const float y = (0.5f * static_cast<float>(v.height) - static_cast<float>(py) - 0.5f) * v.pixel_size;
    const glm::vec3 start_world = v.centre + x * v.right + y * v.up - v.forward * f.diagonal;
    RayContext ray{f, grid, start_world / spacing - 0.5f, v.forward / spacing, v.forward, 0, 0};
    float t0, t1, a0, a1;
    if (!clip_to_box(ray.origin, ray.dir, glm::vec3(-0.5f), glm::vec3(vol.dims()) - 0.5f, t0, t1)) return;
    if (!clip_to_box(ray.origin, ray.dir, f.active_lo, f.active_hi, a0, a1)) return;  // nothing can show
    ray.t_front = t0;
    ray.t_back = t1;
    // Per-ray plane functions s(t) = c0 + c1 t; clipped where s > 0.
    float pc0[32], pc1[32];
    for (std::size_t p = 0; p < f.planes.size(); ++p) {
        pc0[p] = glm::dot(f.planes[p].normal, ray.origin) - f.planes[p].offset;
        pc1[p] = glm::dot(f.planes[p].normal, ray.dir);
    }
    const glm::ivec3 bdims = vol.brick_dims();
    const float inv_depth = 1.0f / std::max(t1 - t0, 1e-6f);
    Segment seg;
    int key = -1;
    int last_brick = -1;
    bool have_value = false;
    auto merge = [&](const Rgba& r) {
        if (f.global == GlobalMode::Dvr) {
            if (f.value_image && !have_value && r.a > 0.004f) {
                out.value = r.value;  // the front-most visible segment
                have_value = true;
            }
            out.rgb += (1.0f - out.a) * r.rgb;
            out.a += (1.0f - out.a) * r.a;
        } else if (r.rank > out.rank) {
            out = r;  // MIP of MIP: the strongest representative wins, in its object's colour
        }
    };
    const float dt = f.step;
    // Samples stay on the lattice t0 + (k + 1/2) dt of the whole box, whatever part of
    // it the active bricks cover, so skipping never moves a sample.
    const float first = t0 + (std::max(std::ceil((a0 - t0) / dt - 0.5f), 0.0f) + 0.5f) * dt;
    const float last = std::min(t1, a1);
    for (float t = first; t < last;) {
        const glm::vec3 p = ray.origin + t * ray.dir;
        // p lies in the box, so p + 0.5 is in [0, n]: truncation needs only the upper bound.
        const int ix = std::min(static_cast<int>(p.x + 0.5f), grid.nx - 1);
        const int iy = std::min(static_cast<int>(p.y + 0.5f), grid.ny - 1);
        const int iz = std::min(static_cast<int>(p.z + 0.5f), grid.nz - 1);
        const int brick = ((iz >> 3) * bdims.y + (iy >> 3)) * bdims.x + (ix >> 3);
        if (brick != last_brick) {
            last_brick = brick;
            if (!f.brick_active[static_cast<std::size_t>(brick)]) {
                // Nothing here can show: jump to the brick's exit. The segment goes on
                // only if the brick holds nothing but its object (MIP, x-ray and local
                // MIP must not be split); otherwise the ray may have left the object.
                const RenderVolume::Brick& br = vol.bricks()[static_cast<std::size_t>(brick)];
                const bool same_object = key >= 0 && br.count == 1 && vol.brick_objects()[br.first] == seg.object;
                if (key >= 0 && !same_object) {
                    merge(seg.finish(vol));
                    key = -1;
                }
                ++stats.bricks_skipped;
                float exit = t1;
                const glm::ivec3 b(ix >> 3, iy >> 3, iz >> 3);
                for (int a = 0; a < 3; ++a) {
                    if (std::abs(ray.dir[a]) < 1e-12f) continue;
                    const float face = ray.dir[a] > 0 ? (b[a] + 1) * 8 - 0.5f : b[a] * 8 - 0.5f;
                    exit = std::min(exit, (face - ray.origin[a]) / ray.dir[a]);
                }
                // Stay on the sample lattice t0 + (k + 1/2) dt.
                const float k = std::floor((exit - t0) / dt - 0.5f) + 1.0f;
                t = std::max(t + dt, t0 + (k + 0.5f) * dt);
                continue;
            }
        }
        ++stats.steps;
        const std::size_t vi = static_cast<std::size_t>(ix) + iy * grid.sy + iz * grid.sz;
        const std::uint16_t obj = grid.label[vi];
        int clipped = 0;
        if (const std::uint32_t bits = f.object_planes[obj]) {
            for (std::size_t pl = 0; pl < f.planes.size(); ++pl)
                if ((bits >> pl & 1u) && pc0[pl] + pc1[pl] * t > 0.0f) clipped = 1;
        }
        const int k = obj * 2 + clipped;
        if (k != key) {
            if (key >= 0) merge(seg.finish(vol));
            key = k;
            seg.start(&f.keys[static_cast<std::size_t>(k)], obj);
            if (!seg.styles->a) {
                static const CompiledStyle kHidden{};
                static const KeyStyles kNone{&kHidden, nullptr, 0.0f, false};
                seg.styles = &kNone;
            }
        }
        if (!seg.done()) {
            Sample smp{grid, p, t, (t - t0) * inv_depth, grid.cell(p)};
            seg.add(smp, ray);
            ++stats.samples;
            if (seg.done() && f.global == GlobalMode::Dvr) {
                // Early ray termination: if this segment already makes the pixel opaque,
                // nothing behind it can show.
                const Rgba r = seg.finish(vol);
                if (out.a + (1.0f - out.a) * r.a > 0.995f) {
                    merge(r);
                    key = -1;
                    ++stats.rays_terminated;
                    break;
                }
            }
        }
        t += dt;
    }
    if (key >= 0) merge(seg.finish(vol));
}

}  // namespace

void render_tile(const Frame& f, int x0, int y0, int x1, int y1, Image& out, RenderStats& stats) {
    const RenderVolume& vol = *f.volume;
    const glm::ivec3 n = vol.dims();
    const Grid grid{vol.intensity(), vol.object_ids(), vol.gradients(), n.x, n.y, n.z,
                    static_cast<std::size_t>(n.x), static_cast<std::size_t>(n.x) * static_cast<std::size_t>(n.y)};
    for (int py = y0; py < y1; ++py)
        for (int px = x0; px < x1; ++px) {
            Rgba r;
            cast(f, grid, px, py, r, stats);
            const std::size_t at = static_cast<std::size_t>(py) * out.width + px;
            if (f.value_image) out.value[at] = r.value;
            // Over the background (straight RGBA in the scene, premultiplied out).
            std::uint8_t* dst = &out.rgba[at * 4];
            for (int c = 0; c < 3; ++c) {
                const float bg = f.background[c] * f.background.a;
                dst[c] = static_cast<std::uint8_t>(std::clamp(r.rgb[c] + (1.0f - r.a) * bg, 0.0f, 1.0f) * 255.0f + 0.5f);
            }
            const float a = r.a + (1.0f - r.a) * f.background.a;
            dst[3] = static_cast<std::uint8_t>(std::clamp(a, 0.0f, 1.0f) * 255.0f + 0.5f);
        }
}

}  // namespace fovea::volume::detail
