// Frame setup and tiling of the two-level renderer; the rays are in detail/ray_caster.cpp.

#include "instruments/volume/renderer.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "instruments/volume/detail/frame.h"
#include "models/parallel.h"

namespace fovea::instruments::volume {

std::string_view to_string(LocalMode m) {
    switch (m) {
        case LocalMode::Dvr:
            return "dvr";
        case LocalMode::Mip:
            return "mip";
        case LocalMode::LocalMip:
            return "lmip";
        case LocalMode::Surface:
            return "surface";
        case LocalMode::Xray:
            return "xray";
        case LocalMode::Contour:
            return "contour";
    }
    return "?";
}

std::optional<LocalMode> parse_local_mode(std::string_view s) {
    for (LocalMode m : {LocalMode::Dvr, LocalMode::Mip, LocalMode::LocalMip, LocalMode::Surface,
                        LocalMode::Xray, LocalMode::Contour})
        if (s == to_string(m)) return m;
    return std::nullopt;
}

std::string_view to_string(ContourVariant v) {
    switch (v) {
        case ContourVariant::Mip:
            return "mip";
        case ContourVariant::LocalMip:
            return "lmip";
        case ContourVariant::DepthCued:
            return "depth";
        case ContourVariant::AlphaBlended:
            return "blend";
    }
    return "?";
}

std::optional<ContourVariant> parse_contour_variant(std::string_view s) {
    for (ContourVariant v : {ContourVariant::Mip, ContourVariant::LocalMip,
                             ContourVariant::DepthCued, ContourVariant::AlphaBlended})
        if (s == to_string(v)) return v;
    return std::nullopt;
}

std::optional<GlobalMode> parse_global_mode(std::string_view s) {
    if (s == "dvr") return GlobalMode::Dvr;
    if (s == "mip") return GlobalMode::MipOfMip;
    return std::nullopt;
}

View make_view(const Camera& camera, glm::vec3 extent, int width, int height) {
    View v;
    v.width = width;
    v.height = height;
    const float yaw = glm::radians(camera.yaw_deg);
    const float pitch = glm::radians(std::clamp(camera.pitch_deg, -89.9f, 89.9f));
    const glm::vec3 eye_dir(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                            std::sin(pitch));
    v.forward = -eye_dir;
    v.right = glm::normalize(glm::cross(v.forward, glm::vec3(0, 0, 1)));
    v.up = glm::cross(v.right, v.forward);
    // The diagonal fits the shorter side: a docked panel is often taller than wide, and
    // fitting the height alone cut the volume off at its sides.
    const float fit = glm::length(extent) / std::max(camera.zoom, 1e-3f);
    const float aspect =
        static_cast<float>(std::max(width, 1)) / static_cast<float>(std::max(height, 1));
    const float view_height = aspect < 1.0f ? fit / aspect : fit;
    v.pixel_size = view_height / static_cast<float>(std::max(height, 1));
    v.centre = extent * 0.5f - (v.right * camera.pan.x + v.up * camera.pan.y) * view_height;
    return v;
}

namespace detail {

void Frame::active_box_from_bricks(const RenderVolume& vol) {
    // Rays start and end at this box: whole rows of empty bricks cost nothing.
    const glm::ivec3 bd = vol.brick_dims();
    glm::ivec3 lo(bd), hi(-1);
    for (int z = 0; z < bd.z; ++z)
        for (int y = 0; y < bd.y; ++y)
            for (int x = 0; x < bd.x; ++x)
                if (brick_active[(static_cast<std::size_t>(z) * bd.y + y) * bd.x + x]) {
                    lo = glm::min(lo, glm::ivec3(x, y, z));
                    hi = glm::max(hi, glm::ivec3(x, y, z));
                }
    if (hi.x < 0) {
        active_lo = glm::vec3(0.0f), active_hi = glm::vec3(-1.0f);
        return;
    }
    active_lo = glm::vec3(lo * RenderVolume::kBrick) - 0.5f;
    active_hi =
        glm::min(glm::vec3((hi + 1) * RenderVolume::kBrick) - 0.5f, glm::vec3(vol.dims()) - 0.5f);
}

void Frame::classify_bricks(const RenderVolume& vol) {
    const glm::ivec3 bd = vol.brick_dims(), n = vol.dims();
    const auto& bricks = vol.bricks();
    const auto& lists = vol.brick_objects();
    brick_key.assign(bricks.size(), kBrickMixed);
    for (int z = 0; z < bd.z; ++z)
        for (int y = 0; y < bd.y; ++y)
            for (int x = 0; x < bd.x; ++x) {
                const std::size_t b = (static_cast<std::size_t>(z) * bd.y + y) * bd.x + x;
                if (!brick_active[b]) {
                    brick_key[b] =
                        bricks[b].count == 1 ? inactive_of(lists[bricks[b].first]) : kBrickInactive;
                    continue;
                }
                if (bricks[b].count != 1) continue;
                const std::uint16_t object = lists[bricks[b].first];
                // A plane decides the clipped side for all the brick's samples only if
                // every corner of their box is on one side (with a margin for rounding).
                const auto [lo, hi] = brick_sample_box({x, y, z}, n);
                int clipped = 0;
                bool uniform = true;
                for (std::size_t p = 0; p < planes.size() && uniform; ++p) {
                    if (!(object_planes[object] >> p & 1u)) continue;
                    float s_min = 1e30f, s_max = -1e30f;
                    for (int c = 0; c < 8; ++c) {
                        const glm::vec3 corner(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y,
                                               c & 4 ? hi.z : lo.z);
                        const float s = glm::dot(planes[p].normal, corner) - planes[p].offset;
                        s_min = std::min(s_min, s), s_max = std::max(s_max, s);
                    }
                    constexpr float kMargin = 1e-4f;
                    if (s_min > kMargin)
                        clipped = 1;
                    else if (s_max >= -kMargin)
                        uniform = false;
                }
                if (uniform || clipped) brick_key[b] = object * 2 + clipped;
            }
}

bool CompiledStyle::contributes(std::uint16_t lo, std::uint16_t hi, std::uint8_t gmax) const {
    if (!active) return false;
    const float vlo = lo / 65535.0f, vhi = hi / 65535.0f;
    switch (mode) {
        case LocalMode::Dvr: {
            const auto b0 = static_cast<std::size_t>(vlo * (kLutSize - 1));
            const auto b1 = static_cast<std::size_t>(vhi * (kLutSize - 1)) + 1;
            return nonzero[std::min<std::size_t>(b1 + 1, kLutSize)] - nonzero[b0] > 0;
        }
        case LocalMode::Mip:
        case LocalMode::LocalMip:
            return vhi > window_low;
        case LocalMode::Surface:
            return label_surface || vhi >= iso;
        case LocalMode::Xray:
            return hi > 0;
        case LocalMode::Contour:
            // The same bound as the per-sample skip (gradient_skip_q): a brick whose
            // samples can only read gradients up to the window's start draws nothing.
            return longest_gradient(gmax) > gradient_low || level_lines > 0;
    }
    return true;
}

namespace {

CompiledStyle compile_style(const ObjectStyle& s, const RenderVolume& vol, float step_voxels,
                            float diagonal, int object) {
    CompiledStyle c;
    c.saturation = vol.objects()[static_cast<std::size_t>(object)].sample_max;
    c.mode = s.mode;
    c.active = s.visible && s.opacity > 0.0f;
    c.colour = glm::clamp(s.colour, 0.0f, 1.0f);
    c.opacity = std::clamp(s.opacity, 0.0f, 1.0f);
    c.window_low = s.window_low;
    c.window_scale = 1.0f / std::max(s.window_high - s.window_low, 1e-4f);
    if (s.mode == LocalMode::Dvr) {
        // Opacity is given per voxel length; a sample step of dt voxels composes
        // 1 - (1 - alpha)^dt (opacity correction).
        c.alpha.resize(kLutSize);
        c.nonzero.resize(kLutSize + 1);
        for (int i = 0; i < kLutSize; ++i) {
            const float v = static_cast<float>(i) / (kLutSize - 1);
            const float a = std::clamp(s.dvr_alpha, 0.0f, 1.0f) * c.window(v);
            c.alpha[static_cast<std::size_t>(i)] =
                a <= 0.0f ? 0.0f : 1.0f - std::pow(1.0f - std::min(a, 0.999f), step_voxels);
            c.nonzero[static_cast<std::size_t>(i) + 1] =
                c.nonzero[static_cast<std::size_t>(i)] + (a > 0.0f ? 1 : 0);
        }
    }
    c.label_surface = s.iso < 0.0f;
    c.iso = s.iso;
    c.lmip_threshold = s.lmip_threshold;
    c.xray_k = s.xray_density / ((vol.value_max() - vol.value_min()) * diagonal);
    c.contour = s.contour;
    c.gradient_low = s.gradient_low;
    c.gradient_scale = 1.0f / std::max(s.gradient_high - s.gradient_low, 1e-4f);
    for (int q = 255; q >= 0; --q)
        if (longest_gradient(q) <= s.gradient_low) {
            c.gradient_skip_q = q;
            break;
        }
    c.exponent = std::clamp(s.contour_exponent, 1, 64);
    c.depth_cue = std::clamp(s.depth_cue, 0.0f, 1.0f);
    c.level_lines = std::max(s.level_lines, 0);
    c.level_axis = std::clamp(s.level_axis, 0, 2);
    c.level_colour = s.level_colour;
    c.shaded = s.shaded;
    c.ambient = s.ambient, c.diffuse = s.diffuse, c.specular = s.specular,
    c.shininess = s.shininess;
    if (c.specular > 0.0f) {
        c.specular_power.resize(kSpecularLutSize + 1);
        for (int i = 0; i <= kSpecularLutSize; ++i)
            c.specular_power[static_cast<std::size_t>(i)] =
                std::pow(static_cast<float>(i) / kSpecularLutSize, c.shininess);
    }
    return c;
}

}  // namespace

Frame compile_frame(const RenderVolume& vol, const Scene& scene, int width, int height,
                    bool value_image) {
    Frame f;
    f.volume = &vol;
    f.view = make_view(scene.camera, vol.extent(), width, height);
    f.global = scene.global;
    f.value_image = value_image;
    f.background = glm::clamp(scene.background, 0.0f, 1.0f);
    const float min_spacing = std::min({vol.spacing().x, vol.spacing().y, vol.spacing().z});
    const float step_voxels = std::clamp(scene.step, 0.05f, 4.0f);
    f.step = step_voxels * min_spacing;
    f.diagonal = glm::length(vol.extent());
    const std::size_t n_objects = vol.objects().size();

    // Styles: per object a, b, and the same for its clipped part (when a plane has one).
    f.planes.clear();
    f.object_planes.assign(n_objects, 0);
    const std::size_t n_planes = std::min<std::size_t>(scene.clip_planes.size(), 32);
    for (std::size_t p = 0; p < n_planes; ++p) {
        const ClipPlane& cp = scene.clip_planes[p];
        // Plane test on box coordinates u = (index + 0.5) / dims, written on index space.
        f.planes.push_back({cp.normal / glm::vec3(vol.dims()),
                            cp.offset - glm::dot(cp.normal, 0.5f / glm::vec3(vol.dims()))});
        if (cp.objects.empty()) {
            for (auto& bits : f.object_planes) bits |= 1u << p;
        } else {
            for (int o : cp.objects)
                if (o >= 0 && static_cast<std::size_t>(o) < n_objects)
                    f.object_planes[static_cast<std::size_t>(o)] |= 1u << p;
        }
    }
    f.styles.reserve(n_objects * 4 + 1);  // no reallocation: keys point into it
    f.styles.emplace_back();              // hidden: for objects and clipped parts without a look
    f.keys.assign(n_objects * 2, {&f.styles.front(), nullptr, 0.0f, false});
    auto add = [&](const ObjectStyle& s, std::size_t object) {
        f.styles.push_back(
            compile_style(s, vol, step_voxels, f.diagonal, static_cast<int>(object)));
        return &f.styles.back();
    };
    for (std::size_t o = 0; o < n_objects && o < scene.looks.size(); ++o) {
        const ObjectLook& look = scene.looks[o];
        KeyStyles& k = f.keys[o * 2];
        k.a = add(look.a, o);
        if (look.mix > 0.0f) {
            k.b = add(look.b, o);
            k.mix = std::min(look.mix, 1.0f);
            if (k.mix >= 1.0f) k.a = k.b, k.b = nullptr, k.mix = 0.0f;
        }
        k.active = k.a->active || (k.b && k.b->active);
        // The clipped part: the style of the first plane that cuts this object and has one.
        KeyStyles& clipped = f.keys[o * 2 + 1];
        for (std::size_t p = 0; p < n_planes; ++p)
            if ((f.object_planes[o] >> p & 1u) && scene.clip_planes[p].clipped_style) {
                clipped.a = add(*scene.clip_planes[p].clipped_style, o);
                clipped.active = clipped.a->active;
                break;
            }
    }
    // Which bricks can contribute under these styles (empty-space skipping per object).
    const auto& bricks = vol.bricks();
    const auto& lists = vol.brick_objects();
    f.brick_active.assign(bricks.size(), 0);
    for (std::size_t b = 0; b < bricks.size(); ++b) {
        const RenderVolume::Brick& br = bricks[b];
        bool on = false;
        for (std::uint32_t i = br.first; i < br.first + br.count && !on; ++i)
            for (int part = 0; part < 2 && !on; ++part) {
                const KeyStyles& k = f.keys[lists[i] * 2u + static_cast<unsigned>(part)];
                on = k.a->contributes(br.min, br.max, br.gradient_max) ||
                     (k.b && k.b->contributes(br.min, br.max, br.gradient_max));
            }
        f.brick_active[b] = on ? 1 : 0;
    }
    f.active_box_from_bricks(vol);
    f.classify_bricks(vol);
    // Lighting in world space from the camera-relative light direction.
    const View& v = f.view;
    const glm::vec3 to_viewer = -v.forward;
    f.light =
        glm::normalize(scene.light.x * v.right + scene.light.y * v.up + scene.light.z * to_viewer);
    f.half = glm::normalize(f.light + to_viewer);
    for (int a = 0; a < 3; ++a) {
        f.shading_rows[a][0] = f.light[a];
        f.shading_rows[a][1] = f.half[a];
        f.shading_rows[a][2] = v.forward[a];
    }
    return f;
}

#if defined(FOVEA_VOLUME_HAVE_X86_64_V3)
namespace x86_64_v3 {
// The same as baseline::render_tile, compiled for AVX2 and FMA (detail/isa.h).
void render_tile(const Frame& frame, int x0, int y0, int x1, int y1, Image& out,
                 RenderStats& stats);
}  // namespace x86_64_v3
#endif

}  // namespace detail

namespace {

using TileRenderer = void (*)(const detail::Frame&, int, int, int, int, Image&, RenderStats&);

bool use_x86_64_v3(const RenderOptions& options) {
#if defined(FOVEA_VOLUME_HAVE_X86_64_V3)
    static const bool cpu_has_it = __builtin_cpu_supports("x86-64-v3");
    return options.x86_64_v3 && cpu_has_it;
#else
    (void)options;
    return false;
#endif
}

TileRenderer tile_renderer(const RenderOptions& options) {
#if defined(FOVEA_VOLUME_HAVE_X86_64_V3)
    if (use_x86_64_v3(options)) return detail::x86_64_v3::render_tile;
#endif
    return detail::baseline::render_tile;
}

}  // namespace

const char* ray_caster_isa(const RenderOptions& options) {
    return use_x86_64_v3(options) ? "x86-64-v3" : "baseline";
}

RenderStats render(const RenderVolume& volume, const Scene& scene, int width, int height,
                   Image& out, const RenderOptions& options) {
    out.width = width;
    out.height = height;
    out.rgba.assign(static_cast<std::size_t>(width) * height * 4, 0);
    if (options.value_image)
        out.value.assign(static_cast<std::size_t>(width) * height, std::nanf(""));
    else
        out.value.clear();
    if (width <= 0 || height <= 0) return {};
    const TileRenderer render_tile = tile_renderer(options);
    detail::Frame frame = detail::compile_frame(volume, scene, width, height, options.value_image);
    if (!options.skip_empty) {
        std::fill(frame.brick_active.begin(), frame.brick_active.end(), 1);
        frame.active_box_from_bricks(volume);
        frame.classify_bricks(volume);
        for (detail::CompiledStyle& s : frame.styles)
            s.gradient_skip_q = -1;  // every contour sample interpolated
    }
    const int tile = std::max(options.tile, 4);
    const int tiles_x = (width + tile - 1) / tile, tiles_y = (height + tile - 1) / tile;
    const int n_tiles = tiles_x * tiles_y;
    const int n_threads = std::clamp(options.threads, 1, n_tiles);
    // Without skipping every brick is active, and the spans would only cost time.
    frame.use_spans = options.skip_empty;
    if (frame.use_spans) frame.ray_spans = detail::active_ray_spans(frame);
    std::vector<RenderStats> stats(static_cast<std::size_t>(n_threads));
    models::parallel_for(static_cast<std::size_t>(n_tiles), n_threads, [&](std::size_t u, int w) {
        const int t = static_cast<int>(u);
        const int x0 = (t % tiles_x) * tile, y0 = (t / tiles_x) * tile;
        render_tile(frame, x0, y0, std::min(x0 + tile, width), std::min(y0 + tile, height), out,
                    stats[static_cast<std::size_t>(w)]);
    });
    RenderStats total;
    for (const RenderStats& s : stats) {
        total.steps += s.steps;
        total.samples += s.samples;
        total.positions_skipped += s.positions_skipped;
        total.rays_terminated += s.rays_terminated;
    }
    return total;
}

ObjectStyle default_style(const RenderVolume& volume, int object, LocalMode mode) {
    ObjectStyle s;
    s.mode = mode;
    const VolumeObject& o = volume.objects().at(static_cast<std::size_t>(object));
    s.colour = o.colour;
    s.visible = o.label != 0;
    const float lo = o.value_min, hi = std::max(o.value_max, o.value_min + 1e-3f);
    s.window_low = lo + 0.1f * (hi - lo);
    s.window_high = hi;
    if (mode == LocalMode::Mip || mode == LocalMode::LocalMip || mode == LocalMode::Xray)
        s.window_low = 0.0f;
    s.lmip_threshold = 0.5f * (lo + hi);
    s.iso = -1.0f;  // the label boundary
    if (mode == LocalMode::Dvr) s.dvr_alpha = 0.5f;
    return s;
}

Scene default_scene(const RenderVolume& volume, LocalMode mode) {
    Scene scene;
    for (std::size_t o = 0; o < volume.objects().size(); ++o)
        scene.looks.push_back({default_style(volume, static_cast<int>(o), mode), {}, 0.0f});
    return scene;
}

}  // namespace fovea::instruments::volume
