#pragma once
// The two-level volume renderer (thesis chapter 2), image order: every pixel casts a
// ray (orthographic, as in the thesis), the ray is split into segments where the object
// label changes, each segment gets a representative from its object's local mode, and
// the representatives are merged by the global mode (DVR compositing or MIP of MIP).
// Empty space is skipped per 8^3 brick given the current styles, DVR rays stop when
// opaque, and image tiles are spread over at most `threads` threads of the shared pool
// (models/parallel.h).
// Thread contract: render() may run on any thread, several at once on one
// RenderVolume; each call writes only its own Image.

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "instruments/volume/render_volume.h"
#include "instruments/volume/style.h"

namespace fovea::instruments::volume {

// An orbit camera around the centre of the volume box.
struct Camera {
    float yaw_deg = 35.0f;    // around the volume's k (z) axis
    float pitch_deg = 25.0f;  // elevation, clamped to +-89.9
    float zoom = 1.0f;        // 1: the box diagonal fills the image's shorter side
    glm::vec2 pan{0.0f};      // in fractions of the view height
};

// The camera frame for an image size (world = (index + 0.5) * spacing).
struct View {
    glm::vec3 centre, forward, right, up;
    float pixel_size = 1.0f;  // world units per pixel
    int width = 0, height = 0;
};
View make_view(const Camera& camera, glm::vec3 extent, int width, int height);

struct Scene {
    std::vector<ObjectLook> looks;  // one per RenderVolume object; objects beyond it are hidden
    GlobalMode global = GlobalMode::Dvr;
    std::vector<ClipPlane> clip_planes;
    Camera camera;
    glm::vec4 background{0.0f, 0.0f, 0.0f, 1.0f};  // straight RGBA, 0..1
    float step = 1.0f;  // sample distance in voxels of the smallest spacing (VTK's default too)
    glm::vec3 light{-0.35f, 0.5f, 1.0f};  // towards the light, in (right, up, towards viewer)
};

// Premultiplied 8-bit RGBA (R, G, B, A bytes; QImage::Format_RGBA8888_Premultiplied),
// rows top to bottom. `value` (when asked for) holds per pixel the front-most visible
// segment's representative value: the maximum for MIP, the integral for x-ray (in data
// units times mm), the value at the hit for surfaces, accumulated alpha for DVR; NaN
// where the ray met nothing.
struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
    std::vector<float> value;
};

struct RenderOptions {
    int threads = 2;  // at most, the calling thread included
    bool value_image = false;
    // Pixels per tile side. Large tiles keep a thread's rays on neighbouring voxels: 64
    // was 4-7% faster than 16 for MIP, shaded DVR and the mixed style (256^3 into
    // 512^2); at 128 two threads end unevenly.
    int tile = 64;
    bool skip_empty = true;  // off only to check that skipping changes nothing
    // The ray caster for AVX2 and FMA (x86-64-v3) where the build and the CPU have it;
    // off: the baseline one, to compare the two.
    bool x86_64_v3 = true;
};

struct RenderStats {
    std::uint64_t steps = 0;              // positions along rays where something can show
    std::uint64_t samples = 0;            // samples taken (interpolated)
    std::uint64_t positions_skipped = 0;  // passed over unsampled: nothing there could show,
                                          // or a MIP segment could not grow there
    std::uint64_t rays_terminated = 0;    // rays stopped early because they were opaque
};

RenderStats render(const RenderVolume& volume, const Scene& scene, int width, int height,
                   Image& out, const RenderOptions& options = {});
// The instruction set of the ray caster render() runs with these options: "x86-64-v3"
// or "baseline".
const char* ray_caster_isa(const RenderOptions& options = {});

// A sensible style for `object` in `mode`: its colour, a window over its own values.
ObjectStyle default_style(const RenderVolume& volume, int object, LocalMode mode);
// Every object but the background (label 0) in `mode`.
Scene default_scene(const RenderVolume& volume, LocalMode mode);

}  // namespace fovea::instruments::volume
