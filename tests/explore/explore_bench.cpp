// The explore panel at the size (#22 item 8): 10^6 items x 10 axes at 1600x900
// on 2 threads. Ours: the preview frame (subsampled, no antialiasing), the full-quality
// frame (every item, antialiased), both with every strip drawn (no strip reused), and
// brush re-evaluation (a composite of smooth range, angle, and, or, not). Peers in the
// same run: a naive QPainter polyline renderer (one polyline per item with its DOI's
// colour and opacity: aliased and on the preview's items for the preview, antialiased on
// every 8th item, its time counted 8 times, for the full frame), and a naive brush interpreter that
// walks the expression tree item by item. Targets: preview <= 30 ms, full <= 150 ms, re-evaluation
// <= 20 ms (#22 item 8), written into the rows' metric names so that results.tsv shows
// each target beside our figure and the peer's. The frames' CPU column is the process'
// CPU time per frame (all threads: MeasureProcessCPUTime), which a loaded machine
// spoils less than the wall time.

#include <benchmark/benchmark.h>

#include <QImage>
#include <QPainter>
#include <QPolygonF>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "instruments/explore/brush_eval.h"
#include "instruments/explore/plot_renderer.h"
#include "tests/bench/bench.h"

using namespace fovea::instruments::explore;

namespace {

constexpr std::size_t kItems = 1'000'000, kAxes = 10;
constexpr int kWidth = 1600, kHeight = 900, kThreads = 2;
constexpr const char* kBrush =
    "or(and(range(s0, -0.2, 0.4, 0.2), not(range(s3, 0.5, 2))), angle(s5, s6, 20, 45))";

// Ten signals of a drive: slow waves of different periods, coupled pairs and noise.
ItemTable make_items() {
    auto grid = std::make_shared<GridData>();
    grid->count = kItems;
    std::uint32_t seed = 7;
    auto noise = [&seed] {
        seed = seed * 1664525u + 1013904223u;
        return static_cast<double>(seed >> 8) / static_cast<double>(1u << 24) - 0.5;
    };
    std::vector<std::string> names;
    for (std::size_t a = 0; a < kAxes; ++a) {
        GridColumn c{"s" + std::to_string(a), "", 0, std::vector<double>(kItems)};
        for (std::size_t i = 0; i < kItems; ++i) {
            const double t = static_cast<double>(i) * 1e-4;
            c.values[i] = std::sin(t * (1.0 + 0.37 * a) + a) + 0.3 * std::sin(t * 13.0 * (a + 1)) +
                          0.1 * noise();
        }
        names.push_back(c.name);
        grid->columns.push_back(std::move(c));
    }
    return *ItemTable::select(std::move(grid), names);
}

struct Fixture {
    ItemTable table = make_items();
    BrushNode brush = *parse_brush(kBrush);
    BoundBrush bound = *BoundBrush::bind(brush, table);
    std::vector<float> doi = bound.evaluate(table, kThreads);
};

Fixture& fixture() {
    static Fixture f;
    return f;
}

PlotRequest request(Quality quality) {
    Fixture& f = fixture();
    PlotRequest r;
    r.table = &f.table;
    r.doi = f.doi;
    for (std::size_t a = 0; a < kAxes; ++a) r.axes.push_back({a});
    r.width = kWidth;
    r.height = kHeight;
    r.quality = quality;
    r.threads = kThreads;
    return r;
}

void frame(benchmark::State& state, Quality quality) {
    PlotRenderer renderer;
    Image out;
    const PlotRequest r = request(quality);
    for (auto _ : state) {
        renderer.clear_cache();
        renderer.render(r, out);
        benchmark::DoNotOptimize(out.rgba.data());
    }
    state.counters["lines"] = static_cast<double>(renderer.stats().lines);
}

void BM_ExplorePreview(benchmark::State& state) {
    frame(state, Quality::Preview);
}
void BM_ExploreFull(benchmark::State& state) {
    frame(state, Quality::Full);
}

// One axis flipped back and forth: the two strips beside it drawn, the others reused.
void BM_ExploreFullOneAxisChanged(benchmark::State& state) {
    PlotRenderer renderer;
    Image out;
    PlotRequest r = request(Quality::Full);
    renderer.render(r, out);
    for (auto _ : state) {
        r.axes[4].flipped = !r.axes[4].flipped;
        renderer.render(r, out);
        benchmark::DoNotOptimize(out.rgba.data());
    }
}

void BM_ExploreBrush(benchmark::State& state) {
    Fixture& f = fixture();
    std::vector<float> doi(f.table.size());
    for (auto _ : state) {
        const BoundBrush bound = *BoundBrush::bind(f.brush, f.table);
        bound.evaluate(f.table, doi, kThreads);
        benchmark::DoNotOptimize(doi.data());
    }
}

// The naive peers.

// A brush tree walked per item, with the angle's normalisation taken once.
float naive_doi(const BrushNode& n, const ItemTable& t, std::size_t i) {
    switch (n.kind) {
        case BrushNode::Kind::Range: {
            const double v = t.column(*t.column_of(n.signal_names[0]))[i];
            if (v >= n.lo && v <= n.hi) return 1.0f;
            if (!(n.falloff > 0.0)) return 0.0f;
            return static_cast<float>(
                std::max(0.0, 1.0 - (v < n.lo ? n.lo - v : v - n.hi) / n.falloff));
        }
        case BrushNode::Kind::Angle: {
            const std::size_t a = *t.column_of(n.signal_names[0]),
                              b = *t.column_of(n.signal_names[1]);
            const double na = (t.column(a)[i] - t.range(a).min) / (t.range(a).max - t.range(a).min);
            const double nb = (t.column(b)[i] - t.range(b).min) / (t.range(b).max - t.range(b).min);
            const double deg = std::atan(nb - na) * 180.0 / M_PI;
            return deg >= n.lo && deg <= n.hi ? 1.0f : 0.0f;
        }
        case BrushNode::Kind::And:
            return std::max(0.0f,
                            naive_doi(n.operands[0], t, i) + naive_doi(n.operands[1], t, i) - 1);
        case BrushNode::Kind::Or:
            return std::min(1.0f, naive_doi(n.operands[0], t, i) + naive_doi(n.operands[1], t, i));
        case BrushNode::Kind::Not:
            return 1.0f - naive_doi(n.operands[0], t, i);
    }
    return 0.0f;
}

void BM_NaiveBrush(benchmark::State& state) {
    Fixture& f = fixture();
    std::vector<float> doi(f.table.size());
    for (auto _ : state) {
        for (std::size_t i = 0; i < f.table.size(); ++i) doi[i] = naive_doi(f.brush, f.table, i);
        benchmark::DoNotOptimize(doi.data());
    }
}

// `time_factor`: the time reported is the measured one times this (the full frame is
// drawn on every 8th item and counted 8 times, or it would take minutes a frame).
void naive_qpainter(benchmark::State& state, bool antialiased, std::size_t stride,
                    double time_factor) {
    Fixture& f = fixture();
    const PlotGeometry g = plot_geometry(kWidth, kHeight, kAxes);
    std::vector<AxisView> axes;
    for (std::size_t a = 0; a < kAxes; ++a) axes.push_back({a});
    const std::vector<AxisMap> maps = axis_maps(f.table, axes, Mapping::MinMax);
    QImage image(kWidth, kHeight, QImage::Format_ARGB32_Premultiplied);
    QPolygonF line(static_cast<int>(kAxes));
    for (auto _ : state) {
        const auto start = std::chrono::steady_clock::now();
        image.fill(QColor(20, 22, 27));
        QPainter p(&image);
        p.setRenderHint(QPainter::Antialiasing, antialiased);
        for (std::size_t i = 0; i < f.table.size(); i += stride) {
            for (std::size_t a = 0; a < kAxes; ++a)
                line[static_cast<int>(a)] =
                    QPointF(g.axis_x[a], g.y_of(maps[a].height(f.table.column(a)[i])));
            const float d = f.doi[i];
            p.setPen(d > 0 ? QColor(36, 122, 222, static_cast<int>(40 + 215 * d))
                           : QColor(150, 154, 162, 12));
            p.drawPolyline(line);
        }
        p.end();
        benchmark::DoNotOptimize(image.bits());
        state.SetIterationTime(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() *
            time_factor);
    }
}

void BM_NaiveQPainterPreview(benchmark::State& state) {
    naive_qpainter(state, false, (kItems + (1u << 17) - 1) / (1u << 17), 1.0);
}
void BM_NaiveQPainterFull(benchmark::State& state) {
    naive_qpainter(state, true, 8, 8.0);
}

}  // namespace

BENCHMARK(BM_ExplorePreview)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_ExploreFull)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_ExploreFullOneAxisChanged)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_ExploreBrush)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_NaiveBrush)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_NaiveQPainterPreview)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_NaiveQPainterFull)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();

FOVEA_BENCH_TIME("explore preview frame, 10^6 items x 10 axes at 1600x900 (target <= 30 ms)",
                 "BM_ExplorePreview/process_time/real_time",
                 "naive QPainter polylines (aliased, same items)",
                 "BM_NaiveQPainterPreview/iterations:1/manual_time", "ms", 1e-6);
FOVEA_BENCH_TIME("explore full-quality frame, 10^6 items x 10 axes at 1600x900 (target <= 150 ms)",
                 "BM_ExploreFull/process_time/real_time",
                 "naive QPainter polylines (antialiased; every 8th item, time x 8)",
                 "BM_NaiveQPainterFull/iterations:1/manual_time", "ms", 1e-6);
FOVEA_BENCH_TIME("explore full-quality frame after one axis changed",
                 "BM_ExploreFullOneAxisChanged/process_time/real_time",
                 "naive QPainter polylines (antialiased; every 8th item, time x 8)",
                 "BM_NaiveQPainterFull/iterations:1/manual_time", "ms", 1e-6);
FOVEA_BENCH_TIME("explore brush re-evaluation, 10^6 items (target <= 20 ms)",
                 "BM_ExploreBrush/real_time", "naive tree-walking interpreter",
                 "BM_NaiveBrush/real_time", "ms", 1e-6);
