#include "instruments/volume/detail/local_modes.h"

namespace fovea::instruments::volume::detail {
inline namespace FOVEA_VOLUME_ISA {

void surface_hit(const CompiledStyle& s, Accumulator& acc, Sample& smp, const RayContext& ray,
                 std::uint16_t object) {
    const Grid& grid = ray.grid;
    const float dt = ray.f.step;
    glm::vec3 hit_p = smp.p;
    glm::vec3 normal;
    float hit_v;
    if (s.label_surface) {
        // The label boundary: refine between the previous sample (outside) and this one
        // by bisection on the object's trilinear indicator.
        if (smp.t - dt >= 0.0f) {
            float lo = smp.t - dt, hi = smp.t;
            for (int it = 0; it < 5; ++it) {
                const float mid = 0.5f * (lo + hi);
                if (grid.mask_at(ray.origin + mid * ray.dir, object) >= 0.5f)
                    hi = mid;
                else
                    lo = mid;
            }
            hit_p = ray.origin + hi * ray.dir;
        }
        const glm::vec3 g = grid.gradient_at(grid.clamped_cell(hit_p));
        // The data gradient gives smooth normals where the boundary is an edge in the
        // data; elsewhere the label map's own gradient.
        normal = glm::length(g) > 0.08f ? -g : -grid.mask_gradient(hit_p, object);
        hit_v = smp.value();
    } else {
        const float v = smp.value();  // at least the isovalue here
        if (acc.prev >= 0.0f && v > acc.prev) {
            const float back = (v - s.iso) / (v - acc.prev);  // linear refinement
            hit_p = smp.p - back * dt * ray.dir;
        }
        normal = -grid.gradient_at(grid.clamped_cell(hit_p));
        hit_v = s.iso;
    }
    acc.hit_rgb = shade(s, shading_dots(ray.f, normal), s.colour);
    acc.hit_value = hit_v;
    acc.hit = true;
    acc.done = true;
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
    r.rank = (s.mode == LocalMode::Mip || s.mode == LocalMode::LocalMip) && acc.best >= 0.0f
                 ? acc.best * (r.a > 0.0f)
                 : r.a;
    return r;
}

}  // namespace FOVEA_VOLUME_ISA
}  // namespace fovea::instruments::volume::detail
