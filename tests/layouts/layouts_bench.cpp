// Layout benchmarks (issue 7, item 7): the spring solver from scratch and for one
// warm-started frame at 100, 500 and 1,000 instruments, against the same model with a
// naive O(n^2) pair search; and the LOD budget for 500 groups against an exact
// dynamic programme over quantised area. Targets for 500 instruments: a warm frame
// within 1 ms, from scratch within 10 ms; the LOD budget within 1 ms.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "layouts/lod_budget.h"
#include "layouts/spring_solver.h"
#include "tests/bench/bench.h"
#include "tests/layouts/random_layout.h"

namespace {

using namespace fovea::layouts;

constexpr glm::vec2 kScreen(1920.0f, 1080.0f);
constexpr float kFill = 0.35f;

SpringConfig config(bool naive) {
    SpringConfig c;
    c.screen = kScreen;
    c.brute_force = naive;
    return c;
}

// A turn of the model by half a degree about the screen centre: every anchor moves by
// up to ~9 px, neighbours alike.
void turn(std::vector<SpringInstrument>& in, float degrees) {
    const float a = degrees * 3.14159265f / 180.0f, c = std::cos(a), s = std::sin(a);
    const glm::vec2 centre = kScreen * 0.5f;
    for (auto& x : in) {
        const glm::vec2 d = x.target - centre;
        x.target = centre + glm::vec2(d.x * c - d.y * s, d.x * s + d.y * c);
    }
}

void scratch(benchmark::State& state, bool naive) {
    const auto in =
        testing::random_instruments(static_cast<std::size_t>(state.range(0)), kFill, 1, kScreen);
    SpringSolver solver(config(naive));
    int iterations = 0;
    std::size_t overlaps = 0;
    for (auto _ : state) {
        solver.reset();
        solver.update(in);
        const SolveStatus st = solver.solve(1000);
        iterations += st.iterations;
        overlaps += st.overlaps;
    }
    state.counters["iterations"] =
        benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
    if (overlaps) state.SkipWithError("overlaps left");
}

void warm(benchmark::State& state, bool naive) {
    auto in =
        testing::random_instruments(static_cast<std::size_t>(state.range(0)), kFill, 1, kScreen);
    SpringSolver solver(config(naive));
    solver.update(in);
    solver.solve(1000);
    int iterations = 0, frame = 0;
    std::size_t overlaps = 0;
    for (auto _ : state) {
        // Back and forth over 10 degrees, so the scene is the same however many frames
        // the timer asks for (turning on and on carries anchors off the screen's corners
        // and crowds its edges, and the result would depend on the run's length).
        state.PauseTiming();
        turn(in, (frame++ / 20) % 2 == 0 ? 0.5f : -0.5f);
        state.ResumeTiming();
        solver.update(in);
        const SolveStatus st = solver.solve(1000);
        iterations += st.iterations;
        overlaps += st.overlaps;
    }
    state.counters["iterations"] =
        benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
    if (overlaps) state.SkipWithError("overlaps left");
}

void BM_SpringScratch(benchmark::State& s) {
    scratch(s, false);
}
void BM_SpringScratchNaive(benchmark::State& s) {
    scratch(s, true);
}
void BM_SpringWarm(benchmark::State& s) {
    warm(s, false);
}
void BM_SpringWarmNaive(benchmark::State& s) {
    warm(s, true);
}
BENCHMARK(BM_SpringScratch)->Arg(100)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SpringScratchNaive)->Arg(100)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SpringWarm)->Arg(100)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SpringWarmNaive)->Arg(100)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond);

// ---- LOD budget -----------------------------------------------------------------

struct Groups {
    std::vector<std::vector<float>> areas;
    std::vector<LodGroup> groups;
    LodConfig config;
};

Groups lod_groups(std::size_t n) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    Groups g;
    g.areas.resize(n);
    double coarse = 0.0, fine = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        // LED, numeric, multi, singles: about 1 : 5 : 20 : 60 (thesis figure 7.5's spread).
        const float led = 400.0f + 400.0f * unit(rng);
        g.areas[i] = {led, led * (4.0f + 2.0f * unit(rng)), led * (16.0f + 8.0f * unit(rng)),
                      led * (50.0f + 20.0f * unit(rng))};
        coarse += g.areas[i].front();
        fine += g.areas[i].back();
        g.groups.push_back({unit(rng), g.areas[i], -1});
    }
    g.config.cap_by_doi = false;      // let every group compete for detail: the hard case
    g.config.keep_doi_order = false;  // the knapsack; BM_LodDoiOrder500 the board's default
    g.config.fill = 1.0f;
    g.config.available_area = static_cast<float>(coarse + 0.2 * (fine - coarse));
    return g;
}

// 500 groups through the budget: the knapsack, or in DOI order (the board's default,
// thesis 7.3.3).
void lod_budget_500(benchmark::State& state, bool doi_order) {
    Groups g = lod_groups(500);
    g.config.keep_doi_order = doi_order;
    LodBudget lod;
    LodResult r;
    for (auto _ : state) {
        lod.assign(g.groups, g.config, r);
        benchmark::DoNotOptimize(r.value);
    }
    if (r.area > r.budget) state.SkipWithError("over budget");
}
void BM_LodBudget500(benchmark::State& state) {
    lod_budget_500(state, false);
}
BENCHMARK(BM_LodBudget500)->Unit(benchmark::kMicrosecond);
void BM_LodDoiOrder500(benchmark::State& state) {
    lod_budget_500(state, true);
}
BENCHMARK(BM_LodDoiOrder500)->Unit(benchmark::kMicrosecond);

// The textbook exact method: dynamic programming over the area budget in 4,096 steps
// (areas rounded up, so the result always fits), O(groups * levels * steps).
void BM_LodDynamicProgramme500(benchmark::State& state) {
    const Groups g = lod_groups(500);
    constexpr std::size_t kSteps = 4096;
    const double step = g.config.available_area * g.config.fill / kSteps;
    std::vector<double> best(kSteps + 1), next(kSteps + 1);
    double value = 0.0;
    for (auto _ : state) {
        // best[c]: the most value with c steps of area to spend on the groups so far.
        std::fill(best.begin(), best.end(), 0.0);
        for (const LodGroup& group : g.groups) {
            std::fill(next.begin(), next.end(), -1e300);
            const int levels = static_cast<int>(group.areas.size());
            for (int l = 0; l < levels; ++l) {
                const auto cost = static_cast<std::size_t>(
                    std::ceil(group.areas[static_cast<std::size_t>(l)] / step));
                const double v = group.doi * l / (levels - 1);
                for (std::size_t c = cost; c <= kSteps; ++c)
                    next[c] = std::max(next[c], best[c - cost] + v);
            }
            best.swap(next);
        }
        value = best[kSteps];
        benchmark::DoNotOptimize(value);
    }
    // Ours must be at least as good as the rounded-up programme (it is exact on the
    // hull and within one upgrade beyond it).
    if (LodBudget().assign(g.groups, g.config).value + 1.0 < value)
        state.SkipWithError("LOD budget lost value");
}
BENCHMARK(BM_LodDynamicProgramme500)->Unit(benchmark::kMillisecond);

FOVEA_BENCH_TIME("spring solver from scratch, 100 instruments", "BM_SpringScratch/100",
                 "naive O(n^2) pairs", "BM_SpringScratchNaive/100", "ms", 1e-6);
FOVEA_BENCH_TIME("spring solver from scratch, 500 instruments", "BM_SpringScratch/500",
                 "naive O(n^2) pairs", "BM_SpringScratchNaive/500", "ms", 1e-6);
FOVEA_BENCH_TIME("spring solver from scratch, 1000 instruments", "BM_SpringScratch/1000",
                 "naive O(n^2) pairs", "BM_SpringScratchNaive/1000", "ms", 1e-6);
FOVEA_BENCH_TIME("spring solver warm frame, 100 instruments", "BM_SpringWarm/100",
                 "naive O(n^2) pairs", "BM_SpringWarmNaive/100", "ms", 1e-6);
FOVEA_BENCH_TIME("spring solver warm frame, 500 instruments", "BM_SpringWarm/500",
                 "naive O(n^2) pairs", "BM_SpringWarmNaive/500", "ms", 1e-6);
FOVEA_BENCH_TIME("spring solver warm frame, 1000 instruments", "BM_SpringWarm/1000",
                 "naive O(n^2) pairs", "BM_SpringWarmNaive/1000", "ms", 1e-6);
FOVEA_BENCH_TIME("LOD budget, 500 groups", "BM_LodBudget500", "DP over 4096 area steps",
                 "BM_LodDynamicProgramme500", "ms", 1e-6);
FOVEA_BENCH_TIME("LOD budget in DOI order, 500 groups", "BM_LodDoiOrder500",
                 "the knapsack (most detail per pixel)", "BM_LodBudget500", "ms", 1e-6);

}  // namespace
