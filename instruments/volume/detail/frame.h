#pragma once
// What one frame of the renderer precomputes from a Scene: each style compiled into
// lookup tables, the styles per (object, clipped) key, which bricks can contribute,
// and the clipping planes. Private to instruments/volume; read-only while rays run.

#include <algorithm>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "instruments/volume/detail/isa.h"
#include "instruments/volume/detail/ray_spans.h"
#include "instruments/volume/render_volume.h"
#include "instruments/volume/renderer.h"
#include "instruments/volume/style.h"

namespace fovea::instruments::volume::detail {

// Rounding to int by truncation, for floats well inside the int range: std::floor and
// std::ceil take a dozen instructions each without SSE4.1.
inline int floor_int(float x) {
    const int i = static_cast<int>(x);
    return i - (x < static_cast<float>(i));
}
inline int ceil_int(float x) {
    return -floor_int(-x);
}

// The index-space box of the samples whose nearest voxel lies in brick b (bricks on
// the far faces are cut to the volume box).
struct BrickBox {
    glm::vec3 lo, hi;
};
inline BrickBox brick_sample_box(glm::ivec3 b, glm::ivec3 dims) {
    const glm::vec3 lo = glm::vec3(b) * float(RenderVolume::kBrick) - 0.5f;
    return {lo, glm::min(lo + float(RenderVolume::kBrick), glm::vec3(dims) - 0.5f)};
}

constexpr int kLutSize = 1024;          // transfer function bins over the normalised value range
constexpr int kSpecularLutSize = 1024;  // intervals of the specular power table over cos 0..1

// The longest gradient (in fractions of the largest) that a trilinear read can give
// where no voxel stores a magnitude byte above q: a stored component is the scaled
// gradient rounded (|error| <= sqrt(3) / 2 of 127 per vector) and the magnitude byte is
// |scaled gradient| / 127 * 255 rounded.
inline float longest_gradient(int q) {
    return (static_cast<float>(q) + 0.5f) / 255.0f + 0.8661f / 127.0f + 1e-5f;
}

struct CompiledStyle {
    LocalMode mode = LocalMode::Dvr;
    bool active = false;  // visible with some opacity
    glm::vec3 colour{0.0f};
    float opacity = 0.0f;
    std::vector<float> alpha;            // DVR: opacity per sample, corrected for the step
    std::vector<std::uint32_t> nonzero;  // DVR: prefix counts of bins with alpha > 0
    float window_low = 0.0f, window_scale = 1.0f;  // t = (v - low) * scale, clamped
    float iso = 0.5f;
    bool label_surface = false;
    float lmip_threshold = 0.5f;
    float saturation =
        2.0f;             // MIP: a segment at this value cannot grow (the object's sample maximum)
    float xray_k = 1.0f;  // t = 1 - exp(-xray_k * integral)
    ContourVariant contour = ContourVariant::Mip;
    float gradient_low = 0.0f, gradient_scale = 1.0f;
    // Contours: a sample whose eight corners all store a magnitude byte of at most this
    // has |grad| <= gradient_low, so g() = 0 there (-1: no such bound).
    int gradient_skip_q = -1;
    int exponent = 4;
    float depth_cue = 0.0f;
    int level_lines = 0, level_axis = 2;
    glm::vec3 level_colour{0.0f};
    bool shaded = true;
    float ambient = 0.25f, diffuse = 0.7f, specular = 0.3f, shininess = 24.0f;
    std::vector<float>
        specular_power;  // cos^shininess at kSpecularLutSize + 1 points, when specular > 0

    // cos^shininess for cos in [0, 1], linear between table points (error below 1e-4
    // for shininess up to about 40: far under one 8-bit level once scaled by specular).
    float specular_of(float cos) const {
        const float x = cos * kSpecularLutSize;
        const int i = std::min(static_cast<int>(x), kSpecularLutSize - 1);
        const float* p = &specular_power[static_cast<std::size_t>(i)];
        return p[0] + (p[1] - p[0]) * (x - static_cast<float>(i));
    }

    float window(float v) const {
        const float t = (v - window_low) * window_scale;
        return std::min(std::max(t, 0.0f), 1.0f);  // minss and maxss: no branch to mispredict
    }
    float gradient_window(float g) const {
        const float t = (g - gradient_low) * gradient_scale;
        return std::min(std::max(t, 0.0f), 1.0f);  // minss and maxss: no branch to mispredict
    }
    // Whether voxels with values in [lo, hi] and gradients up to gmax (both quantised
    // as in RenderVolume::Brick) can change the image.
    bool contributes(std::uint16_t lo, std::uint16_t hi, std::uint8_t gmax) const;
};

struct KeyStyles {
    const CompiledStyle* a = nullptr;  // in a Frame never null: a hidden style if no look
    const CompiledStyle* b = nullptr;  // non-null while blending towards b
    float mix = 0.0f;
    bool active = false;  // a or b active
};

struct Frame {
    const RenderVolume* volume = nullptr;
    View view;
    GlobalMode global = GlobalMode::Dvr;
    std::vector<CompiledStyle> styles;
    std::vector<KeyStyles> keys;  // object * 2 + clipped
    std::vector<std::uint8_t> brick_active;
    // Per brick: the one key (object * 2 + clipped) of every sample whose nearest voxel
    // lies in it, kBrickMixed (labels or clipping differ inside: look them up per
    // sample), or, when nothing in it can show, inactive_of(object) if it holds only
    // that object (a segment of it goes on through the brick) and kBrickInactive if not.
    static constexpr std::int32_t kBrickMixed = -1, kBrickInactive = -2;
    static constexpr std::int32_t inactive_of(std::uint16_t object) { return -3 - object; }
    static constexpr bool inactive(std::int32_t key) { return key <= kBrickInactive; }
    std::vector<std::int32_t> brick_key;
    glm::vec3 active_lo{0.0f},
        active_hi{-1.0f};  // index-space box around the active bricks (empty: none)
    // With empty-space skipping, where rays can meet an active brick.
    RaySpans ray_spans;
    bool use_spans = false;
    struct Plane {
        glm::vec3 normal;  // in index space, scaled so that dot(normal, index) - offset is the test
        float offset;
    };
    std::vector<Plane> planes;
    std::vector<std::uint32_t> object_planes;  // bit p set: plane p applies to the object
    float step = 1.0f;                         // world units between samples
    float diagonal = 1.0f;                     // world length of the box diagonal
    glm::vec3 light{0, 0, 1}, half{0, 0, 1};  // world directions (towards light, Blinn half vector)
    // Column a holds axis a of (light, half, view forward, 0): a gradient g gives the three
    // dot products shading needs as g.x * row 0 + g.y * row 1 + g.z * row 2.
    alignas(16) float shading_rows[3][4] = {};
    glm::vec4 background{0, 0, 0, 1};  // straight RGBA
    bool value_image = false;

    void active_box_from_bricks(const RenderVolume& volume);
    void classify_bricks(const RenderVolume& volume);  // brick_key from brick_active and the planes
};

Frame compile_frame(const RenderVolume& volume, const Scene& scene, int width, int height,
                    bool value_image);

// Casts the rays of one tile into `out`; adds to `stats` (ray_caster.cpp, compiled
// once per instruction set: detail/isa.h).
inline namespace FOVEA_VOLUME_ISA {
void render_tile(const Frame& frame, int x0, int y0, int x1, int y1, Image& out,
                 RenderStats& stats);
}

}  // namespace fovea::instruments::volume::detail
