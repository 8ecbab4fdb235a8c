// Two-level volume rendering, ms per 512x512 frame of the 256^3 uint8 engine phantom
// on 2 threads: every local mode and a three-object mixed style, each against our own
// renderer without empty-space skipping (the naive baseline), and, when VTK is found,
// DVR (shaded, unshaded) and MIP side by side with VTK's CPU ray cast mapper
// (vtkFixedPointVolumeRayCastMapper) on the same volume, view, sample distance and
// image size (vtk_peer.cpp). Mixed and shaded DVR also run on the baseline (SSE2) ray
// caster, to show what the x86-64-v3 one gains on this CPU.

#include <benchmark/benchmark.h>

#include <glm/geometric.hpp>

#include "instruments/volume/renderer.h"
#include "models/volume/phantom.h"
#include "tests/bench/bench.h"
#ifdef FOVEA_HAVE_VTK
#include "tests/volume/vtk_peer.h"
#endif

using namespace fovea;
using namespace fovea::instruments::volume;

namespace {

constexpr int kSize = 256, kImage = 512, kThreads = 2;

struct Fixture {
    models::volume::Phantom phantom = models::volume::make_engine_phantom(kSize, kThreads);
    std::shared_ptr<const RenderVolume> labelled = *RenderVolume::build(
        phantom.intensity, &phantom.labels, phantom.table, {.threads = kThreads});
    // The same voxels as one object, as VTK sees them (no label map).
    std::shared_ptr<const RenderVolume> plain =
        *RenderVolume::build(phantom.intensity, nullptr, {}, {.threads = kThreads});
};

Fixture& fixture() {
    static Fixture f;
    return f;
}

Camera bench_camera() {
    Camera c;
    c.yaw_deg = -55.0f;
    c.pitch_deg = 20.0f;
    c.zoom = 1.3f;
    return c;
}

// The transfer function both renderers use for DVR: opacity ramps from 0 at 10% of
// the value range to 0.4 per voxel at 60%, grey colour.
ObjectStyle shared_dvr(bool shaded) {
    ObjectStyle s;
    s.mode = LocalMode::Dvr;
    s.colour = glm::vec3(0.85f);
    s.window_low = 0.1f, s.window_high = 0.6f, s.dvr_alpha = 0.4f;
    s.shaded = shaded;
    return s;
}

Scene plain_scene(LocalMode mode, bool shaded) {
    const RenderVolume& rv = *fixture().plain;
    Scene s = default_scene(rv, mode);
    if (mode == LocalMode::Dvr) s.looks[1].a = shared_dvr(shaded);
    if (mode == LocalMode::Mip) s.looks[1].a.window_low = 0.0f, s.looks[1].a.window_high = 1.0f;
    s.camera = bench_camera();
    s.step = 1.0f;  // VTK's default sample distance: one voxel
    return s;
}

Scene labelled_scene(LocalMode mode) {
    Scene s = default_scene(*fixture().labelled, mode);
    s.camera = bench_camera();
    return s;
}

// Three objects in three styles (Table 2.1): coolant in focus as a surface, block as
// contours and head as MIP context; the manifold hidden.
Scene mixed_scene() {
    const RenderVolume& rv = *fixture().labelled;
    Scene s = default_scene(rv, LocalMode::Dvr);
    s.looks[models::volume::kBlock].a =
        default_style(rv, models::volume::kBlock, LocalMode::Contour);
    s.looks[models::volume::kCylinderHead].a =
        default_style(rv, models::volume::kCylinderHead, LocalMode::Mip);
    s.looks[models::volume::kCylinderHead].a.opacity = 0.4f;
    s.looks[models::volume::kExhaustManifold].a.visible = false;
    s.looks[models::volume::kCoolantChannels].a =
        default_style(rv, models::volume::kCoolantChannels, LocalMode::Surface);
    s.camera = bench_camera();
    return s;
}

void run(benchmark::State& state, const RenderVolume& rv, const Scene& scene, bool skip,
         bool x86_64_v3 = true) {
    Image img;
    RenderStats stats;
    const RenderOptions options{.threads = kThreads, .skip_empty = skip, .x86_64_v3 = x86_64_v3};
    state.SetLabel(ray_caster_isa(options));
    for (auto _ : state) {
        stats = render(rv, scene, kImage, kImage, img, options);
        benchmark::DoNotOptimize(img.rgba.data());
    }
    state.counters["Msamples"] = static_cast<double>(stats.samples) * 1e-6;
    state.counters["Msteps"] = static_cast<double>(stats.steps) * 1e-6;
    state.counters["Mskipped"] = static_cast<double>(stats.positions_skipped) * 1e-6;
    state.counters["Mterm"] = static_cast<double>(stats.rays_terminated) * 1e-6;
}

void BM_Ours(benchmark::State& state, LocalMode mode, bool skip) {
    run(state, *fixture().labelled, labelled_scene(mode), skip);
}
void BM_OursMixed(benchmark::State& state, bool skip, bool x86_64_v3) {
    run(state, *fixture().labelled, mixed_scene(), skip, x86_64_v3);
}
void BM_OursPlain(benchmark::State& state, LocalMode mode, bool shaded, bool x86_64_v3) {
    run(state, *fixture().plain, plain_scene(mode, shaded), true, x86_64_v3);
}

#define FOVEA_VOLUME_MODE(name, mode)                                                            \
    BENCHMARK_CAPTURE(BM_Ours, name, mode, true)->Unit(benchmark::kMillisecond)->UseRealTime();  \
    BENCHMARK_CAPTURE(BM_Ours, name##_noskip, mode, false)                                       \
        ->Unit(benchmark::kMillisecond)                                                          \
        ->UseRealTime();                                                                         \
    FOVEA_BENCH_TIME("volume " #name " 256^3->512^2 (4 objects)", "BM_Ours/" #name "/real_time", \
                     "ours without empty-space skipping", "BM_Ours/" #name "_noskip/real_time",  \
                     "ms", 1e-6)

FOVEA_VOLUME_MODE(dvr, LocalMode::Dvr);
FOVEA_VOLUME_MODE(mip, LocalMode::Mip);
FOVEA_VOLUME_MODE(lmip, LocalMode::LocalMip);
FOVEA_VOLUME_MODE(surface, LocalMode::Surface);
FOVEA_VOLUME_MODE(xray, LocalMode::Xray);
FOVEA_VOLUME_MODE(contour, LocalMode::Contour);

BENCHMARK_CAPTURE(BM_OursMixed, mixed, true, true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_OursMixed, mixed_noskip, false, true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_OursMixed, mixed_baseline, true, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
FOVEA_BENCH_TIME("volume mixed 3-object style 256^3->512^2", "BM_OursMixed/mixed/real_time",
                 "ours without empty-space skipping", "BM_OursMixed/mixed_noskip/real_time", "ms",
                 1e-6);
FOVEA_BENCH_TIME("volume mixed 3-object style, ray caster for the CPU",
                 "BM_OursMixed/mixed/real_time", "ours, baseline (SSE2) ray caster",
                 "BM_OursMixed/mixed_baseline/real_time", "ms", 1e-6);

BENCHMARK_CAPTURE(BM_OursPlain, dvr_shaded, LocalMode::Dvr, true, true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_OursPlain, dvr_unshaded, LocalMode::Dvr, false, true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_OursPlain, mip, LocalMode::Mip, false, true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_OursPlain, dvr_shaded_baseline, LocalMode::Dvr, true, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
FOVEA_BENCH_TIME("volume shaded DVR, ray caster for the CPU", "BM_OursPlain/dvr_shaded/real_time",
                 "ours, baseline (SSE2) ray caster", "BM_OursPlain/dvr_shaded_baseline/real_time",
                 "ms", 1e-6);

#ifdef FOVEA_HAVE_VTK
void BM_Vtk(benchmark::State& state, LocalMode mode, bool shaded) {
    const Scene scene = plain_scene(mode, shaded);
    const View view = make_view(scene.camera, fixture().plain->extent(), kImage, kImage);
    fovea::bench::VtkPeer peer(fixture().phantom.intensity, kThreads);
    if (!peer.ready()) {
        state.SkipWithError(peer.error().c_str());
        return;
    }
    const ObjectStyle dvr = shared_dvr(shaded);
    peer.configure(mode == LocalMode::Mip, shaded, dvr.window_low, dvr.window_high, dvr.dvr_alpha,
                   view, kImage, kImage);
    for (auto _ : state) peer.render();
}
BENCHMARK_CAPTURE(BM_Vtk, dvr_shaded, LocalMode::Dvr, true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Vtk, dvr_unshaded, LocalMode::Dvr, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Vtk, mip, LocalMode::Mip, false)->Unit(benchmark::kMillisecond)->UseRealTime();
FOVEA_BENCH_TIME("volume shaded DVR 256^3->512^2", "BM_OursPlain/dvr_shaded/real_time",
                 "VTK 9.1 vtkFixedPointVolumeRayCastMapper", "BM_Vtk/dvr_shaded/real_time", "ms",
                 1e-6);
FOVEA_BENCH_TIME("volume unshaded DVR 256^3->512^2", "BM_OursPlain/dvr_unshaded/real_time",
                 "VTK 9.1 vtkFixedPointVolumeRayCastMapper", "BM_Vtk/dvr_unshaded/real_time", "ms",
                 1e-6);
FOVEA_BENCH_TIME("volume MIP 256^3->512^2", "BM_OursPlain/mip/real_time",
                 "VTK 9.1 vtkFixedPointVolumeRayCastMapper", "BM_Vtk/mip/real_time", "ms", 1e-6);
#endif

}  // namespace
