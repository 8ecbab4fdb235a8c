// Numeric checks of the two-level renderer: axis-aligned rays through known volumes.
#include "instruments/volume/renderer.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "instruments/volume/render_volume.h"
#include "models/volume/phantom.h"
#include "tests/support/golden_policy.h"

using namespace fovea;
using namespace fovea::instruments::volume;

namespace {

models::volume::Volume grid(int nx, int ny, int nz, double spacing = 1.0) {
    models::volume::Volume v;
    v.dims = {nx, ny, nz};
    v.spacing = {spacing, spacing, spacing};
    v.voxels.assign(v.size(), 0.0f);
    return v;
}

std::shared_ptr<const RenderVolume> prepare(const models::volume::Volume& values,
                                            const models::volume::Volume* labels,
                                            GradientEstimator g = GradientEstimator::Regression,
                                            const models::volume::LabelTable& table = {}) {
    auto rv = RenderVolume::build(values, labels, table, {.gradients = g, .threads = 2});
    EXPECT_TRUE(rv.has_value()) << (rv ? "" : rv.error());
    return *rv;
}

// A camera looking along -x (yaw 0) or -y (yaw 90) whose pixels are the voxel columns:
// one pixel per voxel, pixel centres on voxel centres.
Camera axis_camera(const RenderVolume& rv, float yaw, int image_height) {
    Camera c;
    c.yaw_deg = yaw;
    c.pitch_deg = 0.0f;
    c.zoom = glm::length(rv.extent()) / (static_cast<float>(image_height) * rv.spacing().z);
    return c;
}

Scene one_mode(const RenderVolume& rv, LocalMode mode) {
    Scene s = default_scene(rv, mode);
    s.step = 1.0f;
    s.background = glm::vec4(0.0f);
    return s;
}

// The largest difference of one channel value between two images of one size.
int max_difference(const Image& a, const Image& b) {
    EXPECT_EQ(a.rgba.size(), b.rgba.size());
    return fovea::testing::diff_rgba8(a.rgba, b.rgba, 0).max_channel;
}

std::uint32_t hash(std::uint32_t x) {
    x ^= x >> 16, x *= 0x7feb352du, x ^= x >> 15, x *= 0x846ca68bu, x ^= x >> 16;
    return x;
}

}  // namespace

TEST(Renderer, MipEqualsTheMaximumAlongAxisAlignedRays) {
    const int nx = 32, ny = 24, nz = 20;
    models::volume::Volume v = grid(nx, ny, nz), labels = grid(nx, ny, nz);
    for (std::size_t i = 0; i < v.size(); ++i) {
        v.voxels[i] = static_cast<float>(1 + hash(static_cast<std::uint32_t>(i)) % 255);
        labels.voxels[i] = 1.0f;
    }
    const auto rv = prepare(v, &labels);
    for (float yaw : {0.0f, 90.0f}) {
        Scene scene = one_mode(*rv, LocalMode::Mip);
        const int width = yaw == 0.0f ? ny : nx;
        scene.camera = axis_camera(*rv, yaw, nz);
        Image img;
        render(*rv, scene, width, nz, img, {.threads = 2, .value_image = true});
        for (int py = 0; py < nz; ++py)
            for (int px = 0; px < width; ++px) {
                const int k = nz - 1 - py;
                float expected = 0.0f;
                if (yaw == 0.0f)
                    for (int i = 0; i < nx; ++i) expected = std::max(expected, v.at(i, px, k));
                else
                    for (int j = 0; j < ny; ++j)
                        expected = std::max(expected, v.at(nx - 1 - px, j, k));
                ASSERT_NEAR(img.value[static_cast<std::size_t>(py) * width + px], expected, 0.02f)
                    << "yaw " << yaw << " pixel " << px << "," << py;
            }
    }
}

// Object 2 is a sheet across every brick, so each ray's object 1 segments run through
// bricks of two objects; values are low with sparse high spikes, so a segment that met a
// spike stops sampling bricks that cannot beat it, and must still see a higher spike
// further on. With MIP of MIP the pixel is the maximum along the whole ray.
TEST(Renderer, MipSegmentsThroughBricksOfTwoObjectsMissNoMaximum) {
    const int nx = 48, ny = 24, nz = 20;
    models::volume::Volume v = grid(nx, ny, nz), labels = grid(nx, ny, nz);
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const std::uint32_t h = hash(static_cast<std::uint32_t>(v.index(i, j, k)));
                v.voxels[v.index(i, j, k)] =
                    static_cast<float>(h % 97 < 3 ? 150 + h % 100 : 1 + h % 100);
                labels.voxels[v.index(i, j, k)] = i % 8 == 5 ? 2.0f : 1.0f;
            }
    const auto rv = prepare(v, &labels);
    Scene scene = one_mode(*rv, LocalMode::Mip);
    scene.global = GlobalMode::MipOfMip;
    for (ObjectLook& look : scene.looks) look.a.visible = true;
    scene.camera = axis_camera(*rv, 0.0f, nz);
    Image img;
    render(*rv, scene, ny, nz, img, {.threads = 2, .value_image = true});
    for (int py = 0; py < nz; ++py)
        for (int px = 0; px < ny; ++px) {
            float expected = 0.0f;
            for (int i = 0; i < nx; ++i) expected = std::max(expected, v.at(i, px, nz - 1 - py));
            ASSERT_NEAR(img.value[static_cast<std::size_t>(py) * ny + px], expected, 0.02f)
                << "pixel " << px << "," << py;
        }
}

TEST(Renderer, XrayOfAUniformCubeIsThicknessTimesValue) {
    for (auto [lo, hi] : {std::pair{10, 29}, std::pair{15, 24}}) {
        const double spacing = 1.5;
        const models::volume::Phantom cube =
            models::volume::make_cube_phantom(40, lo, hi, 100.0f, spacing);
        const auto rv = prepare(cube.intensity, &cube.labels);
        Scene scene = one_mode(*rv, LocalMode::Xray);
        scene.camera = axis_camera(*rv, 0.0f, 40);
        Image img;
        render(*rv, scene, 40, 40, img, {.threads = 2, .value_image = true});
        const double thickness = (hi - lo + 1) * spacing;
        EXPECT_NEAR(img.value[20 * 40 + 20], thickness * 100.0, 0.5) << "cube " << lo << ".." << hi;
        EXPECT_NEAR(img.value[(39 - lo) * 40 + lo], thickness * 100.0, 0.5) << "corner column";
        EXPECT_TRUE(std::isnan(img.value[0])) << "a ray missing the cube has no value";
        EXPECT_EQ(img.rgba[3], 0) << "and stays transparent";
        EXPECT_GT(img.rgba[(20 * 40 + 20) * 4 + 3], 0);
    }
}

TEST(Renderer, ClippingPlaneCutsTheChosenObjectAndCanDrawTheCutPart) {
    const models::volume::Phantom cube = models::volume::make_cube_phantom(40, 10, 29, 100.0f);
    const auto rv = prepare(cube.intensity, &cube.labels);
    Scene scene = one_mode(*rv, LocalMode::Xray);
    scene.camera = axis_camera(*rv, 0.0f, 40);
    // Box coordinate x > 0.5 is voxels 20..39: half of the cube along the ray.
    scene.clip_planes.push_back({.normal = {1, 0, 0}, .offset = 0.5f, .objects = {1}});
    Image img;
    render(*rv, scene, 40, 40, img, {.value_image = true});
    EXPECT_NEAR(img.value[20 * 40 + 20], 10 * 100.0, 0.5);
    // Clipping another object leaves the cube whole.
    scene.clip_planes[0].objects = {0};
    render(*rv, scene, 40, 40, img, {.value_image = true});
    EXPECT_NEAR(img.value[20 * 40 + 20], 20 * 100.0, 0.5);
    // The cut part drawn in MIP: it is the front segment of the ray (view from +x).
    scene.clip_planes[0].objects = {1};
    ObjectStyle mip = default_style(*rv, 1, LocalMode::Mip);
    scene.clip_planes[0].clipped_style = mip;
    render(*rv, scene, 40, 40, img, {.value_image = true});
    EXPECT_NEAR(img.value[20 * 40 + 20], 100.0, 0.01) << "front segment is the MIP of the cut part";
}

TEST(Renderer, RaysSplitIntoSegmentsPerObjectAndMergeByGlobalMode) {
    // Two cubes one behind the other along x: label 1 (value 100) in front, 2 (200) behind.
    models::volume::Volume v = grid(40, 8, 8), labels = grid(40, 8, 8);
    for (int k = 0; k < 8; ++k)
        for (int j = 0; j < 8; ++j)
            for (int i = 0; i < 40; ++i) {
                const int l = i >= 25 && i < 35 ? 1 : i >= 5 && i < 15 ? 2 : 0;
                labels.voxels[labels.index(i, j, k)] = static_cast<float>(l);
                v.voxels[v.index(i, j, k)] = l == 1 ? 100.0f : l == 2 ? 200.0f : 0.0f;
            }
    const auto rv = prepare(v, &labels);
    Scene scene = one_mode(*rv, LocalMode::Mip);
    scene.camera = axis_camera(*rv, 0.0f, 8);
    for (int o : {1, 2}) {
        ObjectStyle& s = scene.looks[static_cast<std::size_t>(o)].a;
        s.window_low = 0.0f, s.window_high = 200.0f / 200.0f;
        s.colour = o == 1 ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    }
    Image img;
    render(*rv, scene, 8, 8, img);
    const std::uint8_t* p = &img.rgba[(4 * 8 + 4) * 4];
    // Front segment: red at t = 0.5 (alpha 0.5); behind it green at t = 1.
    EXPECT_NEAR(p[0], 0.5 * 255, 1.5);
    EXPECT_NEAR(p[1], 0.5 * 255, 1.5);
    EXPECT_NEAR(p[3], 255, 1.5);
    scene.global = GlobalMode::MipOfMip;
    render(*rv, scene, 8, 8, img);
    p = &img.rgba[(4 * 8 + 4) * 4];
    EXPECT_NEAR(p[0], 0, 1.5) << "MIP of MIP: the brighter object wins, in its own colour";
    EXPECT_NEAR(p[1], 255, 1.5);
    // Hidden objects do not contribute.
    scene.looks[2].a.visible = false;
    render(*rv, scene, 8, 8, img);
    p = &img.rgba[(4 * 8 + 4) * 4];
    EXPECT_NEAR(p[0], 0.5 * 255, 1.5);
    EXPECT_NEAR(p[1], 0, 1.5);
}

TEST(Renderer, LocalMipTakesTheFirstMaximumAboveTheThreshold) {
    models::volume::Volume v = grid(40, 4, 4), labels = grid(40, 4, 4);
    for (std::size_t n = 0; n < v.size(); ++n) labels.voxels[n] = 1.0f;
    for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 4; ++j) {
            v.voxels[v.index(30, j, k)] = 150.0f;  // met first (the view comes from +x)
            v.voxels[v.index(10, j, k)] = 250.0f;
            v.voxels[v.index(0, j, k)] = 1.0f;
        }
    const auto rv = prepare(v, &labels);
    Scene scene = one_mode(*rv, LocalMode::LocalMip);
    scene.camera = axis_camera(*rv, 0.0f, 4);
    scene.looks[static_cast<std::size_t>(rv->object_index(1))].a.lmip_threshold = 100.0f / 250.0f;
    Image img;
    render(*rv, scene, 4, 4, img, {.value_image = true});
    EXPECT_NEAR(img.value[2 * 4 + 2], 150.0f, 0.05f);
    scene.looks[static_cast<std::size_t>(rv->object_index(1))].a.lmip_threshold =
        200.0f / 250.0f;  // above the first peak
    render(*rv, scene, 4, 4, img, {.value_image = true});
    EXPECT_NEAR(img.value[2 * 4 + 2], 250.0f, 0.05f);
    scene.looks[static_cast<std::size_t>(rv->object_index(1))].a.mode = LocalMode::Mip;
    scene.looks[static_cast<std::size_t>(rv->object_index(1))].a.lmip_threshold = 100.0f / 250.0f;
    render(*rv, scene, 4, 4, img, {.value_image = true});
    EXPECT_NEAR(img.value[2 * 4 + 2], 250.0f, 0.05f);
}

TEST(Renderer, ContoursAreBrightWhereTheGradientIsAcrossTheView) {
    // A ball: at the centre of the image the gradient points at the viewer (dark, formula
    // 3.1 gives 0), at the rim it lies in the image plane (bright).
    const int n = 48;
    models::volume::Volume v = grid(n, n, n), labels = grid(n, n, n);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const float r = glm::length(glm::vec3(i, j, k) - glm::vec3((n - 1) / 2.0f));
                v.voxels[v.index(i, j, k)] =
                    200.0f * std::clamp(0.5f - (r - 16.0f) / 2.0f, 0.0f, 1.0f);
                labels.voxels[v.index(i, j, k)] = 1.0f;
            }
    const auto rv = prepare(v, &labels);
    Scene scene = one_mode(*rv, LocalMode::Contour);
    scene.camera = axis_camera(*rv, 0.0f, n);
    scene.looks[static_cast<std::size_t>(rv->object_index(1))].a.colour = glm::vec3(1.0f);
    Image img;
    render(*rv, scene, n, n, img);
    const int centre = img.rgba[((n / 2) * n + n / 2) * 4];
    const int rim = img.rgba[((n / 2) * n + n / 2 + 16) * 4];  // 16 voxels out: on the surface
    EXPECT_LT(centre, 13);
    EXPECT_GT(rim, 150);
    // The blended variant keeps the same contrast.
    scene.looks[static_cast<std::size_t>(rv->object_index(1))].a.contour =
        ContourVariant::AlphaBlended;
    render(*rv, scene, n, n, img, {.value_image = true});
    EXPECT_LT(img.rgba[((n / 2) * n + n / 2) * 4], 20);
    EXPECT_GT(img.rgba[((n / 2) * n + n / 2 + 16) * 4], 100);
}

TEST(Renderer, RegressionGradientsAreSmootherThanCentralDifferences) {
    // A noisy ball: the regression estimator (section 3.3) should point closer to the
    // true radial normal than central differences.
    const int n = 40;
    models::volume::Volume v = grid(n, n, n);
    const glm::vec3 c((n - 1) / 2.0f);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const float r = glm::length(glm::vec3(i, j, k) - c);
                const float noise =
                    static_cast<float>(hash(static_cast<std::uint32_t>(v.index(i, j, k))) % 41) -
                    20.0f;
                v.voxels[v.index(i, j, k)] =
                    200.0f * std::clamp(0.5f - (r - 12.0f) / 4.0f, 0.0f, 1.0f) + noise;
            }
    auto error = [&](GradientEstimator e) {
        const auto rv = prepare(v, nullptr, e);
        double sum = 0;
        int count = 0;
        for (int k = 0; k < n; ++k)
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    const glm::vec3 d = glm::vec3(i, j, k) - c;
                    if (std::abs(glm::length(d) - 12.0f) > 1.0f) continue;
                    const std::int8_t* q = rv->gradients() + rv->voxel(i, j, k) * 4;
                    const glm::vec3 g(q[0], q[1], q[2]);
                    sum += std::acos(
                        std::clamp(glm::dot(glm::normalize(-g), glm::normalize(d)), -1.0f, 1.0f));
                    ++count;
                }
        return sum / count;
    };
    const double central = error(GradientEstimator::CentralDifferences);
    const double regression = error(GradientEstimator::Regression);
    EXPECT_LT(regression, central * 0.8)
        << "mean angular error: regression " << regression << ", central " << central;
}

TEST(Renderer, AtZoomOneTheWholeBoxIsInTheImageWhateverItsShape) {
    const glm::vec3 extent(120.0f, 80.0f, 60.0f);
    for (const auto& [width, height] :
         {std::pair{300, 100}, std::pair{100, 300}, std::pair{200, 200}})
        for (float yaw : {0.0f, 35.0f, 90.0f, 200.0f}) {
            Camera camera;
            camera.yaw_deg = yaw;
            const View v = make_view(camera, extent, width, height);
            float reach_x = 0.0f, reach_y = 0.0f;  // furthest box corner from the centre, in pixels
            for (int c = 0; c < 8; ++c) {
                const glm::vec3 corner(c & 1 ? extent.x : 0.0f, c & 2 ? extent.y : 0.0f,
                                       c & 4 ? extent.z : 0.0f);
                reach_x = std::max(reach_x,
                                   std::abs(glm::dot(corner - v.centre, v.right)) / v.pixel_size);
                reach_y =
                    std::max(reach_y, std::abs(glm::dot(corner - v.centre, v.up)) / v.pixel_size);
            }
            EXPECT_LE(reach_x, 0.5f * width + 1e-3f) << width << "x" << height << " yaw " << yaw;
            EXPECT_LE(reach_y, 0.5f * height + 1e-3f) << width << "x" << height << " yaw " << yaw;
            // And it fills the shorter side: the diagonal is that side's length.
            EXPECT_NEAR(glm::length(extent) / v.pixel_size, std::min(width, height), 0.01f);
        }
}

TEST(Renderer, SkippingEmptyBricksAndThreadCountDoNotChangeTheImage) {
    const models::volume::Phantom ph = models::volume::make_engine_phantom(64);
    const auto rv = prepare(ph.intensity, &ph.labels);
    for (LocalMode mode :
         {LocalMode::Dvr, LocalMode::Surface, LocalMode::Contour, LocalMode::Mip}) {
        Scene scene = default_scene(*rv, mode);
        Image a, b, c;
        const RenderStats skipped = render(*rv, scene, 96, 96, a, {.threads = 2});
        const RenderStats full = render(*rv, scene, 96, 96, b, {.threads = 2, .skip_empty = false});
        render(*rv, scene, 96, 96, c, {.threads = 3, .tile = 7});
        EXPECT_GT(skipped.positions_skipped, 0u) << to_string(mode);
        EXPECT_LT(skipped.steps, full.steps) << to_string(mode);
        EXPECT_EQ(a.rgba, c.rgba) << to_string(mode);
        EXPECT_LE(max_difference(a, b), 2) << to_string(mode);
    }
    Scene surface = default_scene(*rv, LocalMode::Surface);
    Image img;
    EXPECT_GT(render(*rv, surface, 64, 64, img).rays_terminated, 100u)
        << "opaque surfaces end their rays";
}

// Contour samples whose cell stores no gradient byte that can reach the window are
// skipped without interpolating: g() is 0 there. Without any skipping (every sample
// interpolated) the image is the same, for windows that start low, in the middle and
// high, and with level lines.
TEST(Renderer, ContourSamplesSkippedByTheGradientBoundChangeNothing) {
    const models::volume::Phantom ph = models::volume::make_engine_phantom(64);
    const auto rv = prepare(ph.intensity, &ph.labels);
    for (float low : {0.02f, 0.1f, 0.3f})
        for (int lines : {0, 4}) {
            Scene scene = default_scene(*rv, LocalMode::Contour);
            for (ObjectLook& look : scene.looks) {
                look.a.gradient_low = low;
                look.a.gradient_high = low + 0.2f;
                look.a.level_lines = lines;
            }
            Image skipped, full;
            render(*rv, scene, 96, 96, skipped, {.threads = 2});
            render(*rv, scene, 96, 96, full, {.threads = 2, .skip_empty = false});
            EXPECT_EQ(max_difference(skipped, full), 0)
                << "window from " << low << ", level lines " << lines;
        }
}

// Rays start and stop at the splatted bounding spheres of the active bricks: whatever
// the camera (zoomed in so that most bricks lie off the image, panned, looking straight
// down, a single small object visible), the image is the one without any skipping, and
// a ray that meets no active brick shows the background.
TEST(Renderer, RaySpansFromActiveBricksChangeNothingFromAnyView) {
    const models::volume::Phantom ph = models::volume::make_engine_phantom(64);
    const auto rv = prepare(ph.intensity, &ph.labels);
    Scene one = default_scene(*rv, LocalMode::Surface);
    for (std::size_t o = 0; o < one.looks.size(); ++o)
        one.looks[o].a.visible = o == models::volume::kCoolantChannels;
    struct Case {
        Scene scene;
        Camera camera;
    };
    std::vector<Case> views;
    for (const Scene& s :
         {default_scene(*rv, LocalMode::Dvr), default_scene(*rv, LocalMode::Mip), one}) {
        views.push_back(
            {s, Camera{.yaw_deg = 20.0f, .pitch_deg = 10.0f, .zoom = 4.0f, .pan = {0.3f, -0.2f}}});
        views.push_back({s, Camera{.yaw_deg = -80.0f, .pitch_deg = 89.0f, .zoom = 1.0f}});
        views.push_back({s, Camera{.yaw_deg = 135.0f, .pitch_deg = -40.0f, .zoom = 0.7f}});
    }
    for (Case& v : views) {
        v.scene.camera = v.camera;
        Image spans, full;
        const RenderStats skipped = render(*rv, v.scene, 80, 60, spans, {.threads = 2});
        const RenderStats all =
            render(*rv, v.scene, 80, 60, full, {.threads = 2, .skip_empty = false});
        EXPECT_LT(skipped.steps, all.steps);
        EXPECT_LE(max_difference(spans, full), 2)
            << "yaw " << v.camera.yaw_deg << " zoom " << v.camera.zoom;
    }
}

// Where the CPU has AVX2 and FMA, render() runs a second build of the ray caster
// (x86-64-v3, with the label bits of masked bricks gathered eight at a time). It draws
// what the baseline draws, up to fused multiply-add rounding, in every local mode, both
// global modes, with clipping, with styles on the way between two, and from a view
// where rays cross many bricks of two to four objects.
TEST(Renderer, TheX86_64V3RayCasterDrawsWhatTheBaselineDraws) {
    if (std::string(ray_caster_isa()) != "x86-64-v3")
        GTEST_SKIP() << "this build or CPU has no x86-64-v3 ray caster";
    EXPECT_STREQ(ray_caster_isa({.x86_64_v3 = false}), "baseline");
    const models::volume::Phantom ph = models::volume::make_engine_phantom(64);
    const auto rv = prepare(ph.intensity, &ph.labels);
    std::vector<std::pair<std::string, Scene>> scenes;
    for (LocalMode mode : {LocalMode::Dvr, LocalMode::Mip, LocalMode::LocalMip, LocalMode::Surface,
                           LocalMode::Xray, LocalMode::Contour}) {
        scenes.emplace_back(std::string(to_string(mode)), default_scene(*rv, mode));
        Scene global_mip = default_scene(*rv, mode);
        global_mip.global = GlobalMode::MipOfMip;
        scenes.emplace_back(std::string(to_string(mode)) + ", global MIP", global_mip);
    }
    Scene mixed = default_scene(*rv, LocalMode::Dvr);
    mixed.looks[models::volume::kBlock].a =
        default_style(*rv, models::volume::kBlock, LocalMode::Contour);
    mixed.looks[models::volume::kCylinderHead].a =
        default_style(*rv, models::volume::kCylinderHead, LocalMode::Mip);
    mixed.looks[models::volume::kCoolantChannels].a =
        default_style(*rv, models::volume::kCoolantChannels, LocalMode::Surface);
    mixed.looks[models::volume::kExhaustManifold].b =
        default_style(*rv, models::volume::kExhaustManifold, LocalMode::Xray);
    mixed.looks[models::volume::kExhaustManifold].mix = 0.4f;
    mixed.clip_planes.push_back(
        {.normal = {0, 1, 0},
         .offset = 0.45f,
         .objects = {models::volume::kBlock},
         .clipped_style = default_style(*rv, models::volume::kBlock, LocalMode::Surface)});
    scenes.emplace_back("mixed, blended and clipped", mixed);
    for (auto& [name, scene] : scenes)
        for (const Camera& camera :
             {Camera{}, Camera{.yaw_deg = -55.0f, .pitch_deg = 20.0f, .zoom = 1.3f}}) {
            scene.camera = camera;
            Image wide, baseline;
            const RenderStats w = render(*rv, scene, 96, 96, wide, {.threads = 2});
            const RenderStats b =
                render(*rv, scene, 96, 96, baseline, {.threads = 2, .x86_64_v3 = false});
            EXPECT_LE(max_difference(wide, baseline), 2) << name << ", yaw " << camera.yaw_deg;
            EXPECT_NEAR(static_cast<double>(w.samples), static_cast<double>(b.samples),
                        1e-3 * b.samples)
                << name << ", yaw " << camera.yaw_deg;
        }
}

// Bricks of two to four objects carry label planes that give every voxel's object;
// with five objects a brick has none (its rays read the object map). Brick 0 holds
// four objects (quadrants), brick 1 three (slabs), brick 2 two, brick 3 five.
TEST(RenderVolume, LabelPlanesGiveEveryVoxelsObjectInBricksOfUpToFourObjects) {
    constexpr int kB = RenderVolume::kBrick;
    models::volume::Volume values = grid(4 * kB, kB, kB), labels = grid(4 * kB, kB, kB);
    for (int k = 0; k < kB; ++k)
        for (int j = 0; j < kB; ++j)
            for (int i = 0; i < 4 * kB; ++i) {
                const int x = i % kB;
                int label = 0;
                switch (i / kB) {
                    case 0:
                        label = 1 + (x >= kB / 2) + 2 * (j >= kB / 2);
                        break;
                    case 1:
                        label = 1 + x * 3 / kB;
                        break;
                    case 2:
                        label = x + j + k < kB ? 2 : 4;
                        break;
                    case 3:
                        label = x < 4 ? x + 1 : (j + k) % 2 == 0 ? 5 : 1;
                        break;
                }
                const std::size_t v = (static_cast<std::size_t>(k) * kB + j) * 4 * kB + i;
                labels.voxels[v] = label;
                values.voxels[v] = 10.0 * label;
            }
    const auto rv = prepare(values, &labels);
    ASSERT_EQ(rv->brick_dims(), glm::ivec3(4, 1, 1));
    const int expected_count[4] = {4, 3, 2, 5};
    for (int b = 0; b < 4; ++b) {
        const RenderVolume::Brick& br = rv->bricks()[static_cast<std::size_t>(b)];
        ASSERT_EQ(br.count, expected_count[b]) << "brick " << b;
        if (br.count > RenderVolume::kMaxMaskedObjects) {
            EXPECT_EQ(br.labels, RenderVolume::kNoLabelMask);
            continue;
        }
        ASSERT_NE(br.labels, RenderVolume::kNoLabelMask) << "brick " << b;
        const RenderVolume::LabelMask* planes = &rv->label_masks()[br.labels];
        int wrong = 0;
        for (int k = 0; k < kB; ++k)
            for (int j = 0; j < kB; ++j)
                for (int x = 0; x < kB; ++x) {
                    const int bit = x + kB * (j + kB * k);
                    unsigned place = planes[0][bit >> 6] >> (bit & 63) & 1u;
                    if (br.count > 2) place |= (planes[1][bit >> 6] >> (bit & 63) & 1u) << 1;
                    ASSERT_LT(place, br.count);
                    const std::uint16_t object = rv->brick_objects()[br.first + place];
                    wrong += object != rv->object_at(b * kB + x, j, k);
                }
        EXPECT_EQ(wrong, 0) << "brick " << b;
    }
}

// The object map is stored brick by brick; on a grid whose sides are not multiples of
// the brick the far bricks are partial, and every voxel must still read its own label.
TEST(RenderVolume, TheObjectMapGivesEveryVoxelItsLabelInPartialBricksToo) {
    models::volume::Volume values = grid(13, 10, 9), labels = grid(13, 10, 9);
    for (std::size_t v = 0; v < labels.voxels.size(); ++v) {
        labels.voxels[v] = static_cast<float>(hash(static_cast<std::uint32_t>(v)) % 7);
        values.voxels[v] = static_cast<float>(v % 50);
    }
    const auto rv = prepare(values, &labels);
    ASSERT_EQ(rv->brick_dims(), glm::ivec3(2, 2, 2));
    int wrong = 0;
    std::vector<bool> taken(8 * RenderVolume::kBrickVoxels, false);
    for (int k = 0; k < 9; ++k)
        for (int j = 0; j < 10; ++j)
            for (int i = 0; i < 13; ++i) {
                const float label = labels.voxels[(static_cast<std::size_t>(k) * 10 + j) * 13 + i];
                wrong += rv->objects()[rv->object_at(i, j, k)].label != static_cast<int>(label);
                const std::size_t slot = rv->object_slot(i, j, k);
                ASSERT_LT(slot, taken.size()) << i << "," << j << "," << k;
                EXPECT_FALSE(taken[slot]) << "two voxels share entry " << slot;
                taken[slot] = true;
            }
    EXPECT_EQ(wrong, 0);
}

TEST(RenderVolume, ObjectsComeFromTheLabelMapWithNamesAndLookup) {
    const models::volume::Phantom ph = models::volume::make_engine_phantom(32);
    const auto rv = prepare(ph.intensity, &ph.labels, GradientEstimator::Regression, ph.table);
    ASSERT_EQ(rv->objects().size(), 5u);
    EXPECT_EQ(rv->find_object("exhaust_manifold"), 3);
    EXPECT_EQ(rv->find_object("3"), 3);
    EXPECT_EQ(rv->find_object("crankshaft"), -1);
    EXPECT_EQ(rv->objects()[4].name, "coolant_channels");
    EXPECT_GT(rv->objects()[1].voxels, rv->objects()[4].voxels);
    models::volume::Volume wrong = grid(8, 8, 8);
    EXPECT_FALSE(RenderVolume::build(ph.intensity, &wrong, {}).has_value());
}
