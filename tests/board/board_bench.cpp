// The board at display rate while the demo runs live at 10x: frame time (tick + paint
// at 1920x1080) against the same board with every instrument's static cache off (the
// naive repaint-everything baseline), and the latency from a sample's data time to the
// frame that shows it, against the 60 Hz frame budget. And a board of 500 groups in edit
// mode (a handle at each of its 500 anchors) against the same board outside it, for the
// 8 ms target of issue #20 item 10; and the first frame after switching views (the same
// 500 groups spread over 5 [[view]] tabs) against that single-view board, for the 16 ms
// target of issue #20 item 4. And the 500 groups while the camera turns, with the anchors
// hidden by the model tested every frame, against the same without occlusion (item 7).

#include <benchmark/benchmark.h>

#include <QApplication>
#include <QImage>
#include <algorithm>
#include <filesystem>
#include <thread>

#include "runtime/app/board/board_view.h"
#include "runtime/app/gui/palette.h"
#include "runtime/app/gui/view_tabs.h"
#include "runtime/project.h"
#include "runtime/session.h"
#include "runtime/view_boards.h"
#include "tests/bench/bench.h"

namespace {

using namespace fovea;
namespace fs = std::filesystem;
constexpr double kSpeed = 10.0;
const QSize kSize(1920, 1080);

QApplication& application() {
    static int argc = 1;
    static char name[] = "board_bench";
    static char* argv[] = {name, nullptr};
    static QApplication app(argc, argv);
    app.setPalette(runtime::app::gui::control_room_palette());
    app.setFont(QFont("DejaVu Sans", 10));
    return app;
}

struct LiveDemo {
    std::unique_ptr<runtime::Session> session;
    std::unique_ptr<runtime::app::board::BoardView> view;

    explicit LiveDemo(bool static_cache) {
        application();
        static const auto project =
            runtime::load_project(fs::path(FOVEA_SOURCE_DIR) / "models/demo/demo.toml").value();
        runtime::SessionOptions options;
        options.sim_speed = kSpeed;
        session = runtime::Session::create(project, options).value();
        auto content =
            runtime::app::board::build_board_content(session->project(), session->registry())
                .value();
        for (auto& g : content.groups)
            for (std::size_t level = 0; level < g.tree->level_count(); ++level)
                for (auto& instrument : g.tree->instruments(level))
                    instrument.set_static_cache(static_cache);
        view = std::make_unique<runtime::app::board::BoardView>(*session, std::move(content));
        view->resize(kSize);
        session->start();
        // Into the scenario, so alarms put groups at their finer levels.
        while (session->engine().stats().data_time_ns < 60'000'000'000LL)
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ~LiveDemo() { session->stop(); }
};

// The demo's groups copied to 500, each at an anchor of its own on a grid over the car.
runtime::Project many_groups(const runtime::Project& demo) {
    constexpr int kGroups = 500;
    runtime::Project p = demo;
    p.groups.clear();
    p.anchors.clear();
    for (int i = 0; i < kGroups; ++i) {
        models::display::GroupConfig g =
            demo.groups[static_cast<std::size_t>(i) % demo.groups.size()];
        g.name += "_" + std::to_string(i);
        g.anchor = "a" + std::to_string(i);
        p.groups.push_back(g);
        models::scene::Anchor a;
        a.name = g.anchor;
        a.position = {-2.0f + 4.0f * static_cast<float>(i % 25) / 24.0f,
                      -0.9f + 1.8f * static_cast<float>((i / 25) % 5) / 4.0f,
                      0.2f + 1.2f * static_cast<float>(i / 125) / 3.0f};
        p.anchors.push_back(a);
    }
    return p;
}

struct Frames500 {
    bool edit_mode = false;
    bool orbiting = false;  // the camera turns by half a degree each frame
    bool occlusion = true;  // false: the model hides no anchor (the cost without occlusion)
};

void run_500_frames(benchmark::State& state, Frames500 how) {
    application();
    static const auto project = many_groups(
        runtime::load_project(fs::path(FOVEA_SOURCE_DIR) / "models/demo/demo.toml").value());
    runtime::SessionOptions options;
    options.sim_speed = kSpeed;
    auto session = runtime::Session::create(project, options).value();
    auto content =
        runtime::app::board::build_board_content(session->project(), session->registry()).value();
    if (!how.occlusion) content.occlusion = runtime::app::board::AnchorOcclusion();
    runtime::app::board::BoardView view(*session, std::move(content));
    view.resize(kSize);
    view.set_edit_mode(how.edit_mode);
    session->start();
    QImage image(kSize, QImage::Format_ARGB32_Premultiplied);
    for (int i = 0; i < 30; ++i) view.tick(session->engine().stats().data_time_ns);  // settle
    for (auto _ : state) {
        if (how.orbiting) view.camera().orbit(0.5f, 0.0f);
        view.tick(session->engine().stats().data_time_ns);
        view.render(&image);
        benchmark::DoNotOptimize(image.constBits());
    }
    session->stop();
}
void run_edit_frames(benchmark::State& state, bool edit_mode) {
    run_500_frames(state, {.edit_mode = edit_mode});
}
void BM_BoardFrame500EditMode(benchmark::State& state) {
    run_edit_frames(state, true);
}
void BM_BoardFrame500(benchmark::State& state) {
    run_edit_frames(state, false);
}
BENCHMARK(BM_BoardFrame500EditMode)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_BoardFrame500)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// The 500 groups while the operator turns the model: every frame the camera moved, so
// every anchor is tested against the model's faces again (the cache cannot help), and
// hidden ones are drawn dashed; against the same frames with no anchor hidden.
void BM_BoardFrame500Orbiting(benchmark::State& state) {
    run_500_frames(state, {.orbiting = true});
}
void BM_BoardFrame500OrbitingNoOcclusion(benchmark::State& state) {
    run_500_frames(state, {.orbiting = true, .occlusion = false});
}
BENCHMARK(BM_BoardFrame500Orbiting)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_BoardFrame500OrbitingNoOcclusion)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

// The 500 groups over 5 views of 100 each (the [project] model in every view); each
// iteration switches to the next tab and draws its board's first frame (tick + paint).
void BM_ViewSwitch500(benchmark::State& state) {
    application();
    constexpr int kViews = 5;
    static const auto project = [] {
        runtime::Project p = many_groups(
            runtime::load_project(fs::path(FOVEA_SOURCE_DIR) / "models/demo/demo.toml").value());
        for (int v = 0; v < kViews; ++v) {
            models::scene::View view;
            view.name = "view" + std::to_string(v);
            for (std::size_t g = 0; g < p.groups.size(); ++g)
                if (static_cast<int>(g) % kViews == v) view.groups.push_back(p.groups[g].name);
            p.views.push_back(view);
        }
        return p;
    }();
    runtime::SessionOptions options;
    options.sim_speed = kSpeed;
    auto session = runtime::Session::create(project, options).value();
    std::vector<runtime::app::board::BoardView*> boards;
    std::vector<QString> names;
    for (const auto& view : runtime::view_boards(session->project())) {
        boards.push_back(new runtime::app::board::BoardView(
            *session,
            runtime::app::board::build_board_content(session->project(), view, session->registry())
                .value()));
        boards.back()->resize(kSize);
        names.push_back(QString::fromStdString(view.name));
    }
    runtime::app::gui::ViewTabs tabs(boards, names);
    for (auto* board : boards) board->resize(kSize);  // the tabs are never shown
    session->start();
    QImage image(kSize, QImage::Format_ARGB32_Premultiplied);
    for (auto* board : boards)  // every view laid out once, as after a first look at each
        for (int i = 0; i < 30; ++i) board->tick(session->engine().stats().data_time_ns);
    int tab = 0;
    for (auto _ : state) {
        tab = (tab + 1) % kViews;
        tabs.setCurrentIndex(tab);
        auto& board = tabs.current_board();
        board.tick(session->engine().stats().data_time_ns);
        board.render(&image);
        benchmark::DoNotOptimize(image.constBits());
    }
    session->stop();
}
BENCHMARK(BM_ViewSwitch500)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void run_frames(benchmark::State& state, bool static_cache, bool context_blur = false) {
    LiveDemo demo(static_cache);
    demo.view->set_context_blur(context_blur);
    QImage image(kSize, QImage::Format_ARGB32_Premultiplied);
    for (auto _ : state) {
        demo.view->tick(demo.session->engine().stats().data_time_ns);
        demo.view->render(&image);
        benchmark::DoNotOptimize(image.constBits());
    }
}

void BM_BoardFrame(benchmark::State& state) {
    run_frames(state, true);
}
void BM_BoardFrameNaive(benchmark::State& state) {
    run_frames(state, false);
}
// With the context blurred by DOI (SDOF): what the GUI thread spends per frame (the
// compositing itself runs on the board's blur worker).
void BM_BoardFrameBlurred(benchmark::State& state) {
    run_frames(state, true, true);
}
BENCHMARK(BM_BoardFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_BoardFrameBlurred)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_BoardFrameNaive)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// 300 frames at 60 Hz: how old the newest data on screen is when the frame is done.
void BM_DisplayLatency(benchmark::State& state) {
    LiveDemo demo(true);
    QImage image(kSize, QImage::Format_ARGB32_Premultiplied);
    std::vector<double> latencies;
    for (auto _ : state) {
        const auto start = std::chrono::steady_clock::now();
        const std::int64_t shown = demo.session->engine().stats().data_time_ns;
        demo.view->tick(shown);
        demo.view->render(&image);
        const auto now = demo.session->sources().front()->data_time_now();
        if (now) latencies.push_back(static_cast<double>(*now - shown) * 1e-6 / kSpeed);
        std::this_thread::sleep_until(start + std::chrono::microseconds(16'667));
    }
    std::sort(latencies.begin(), latencies.end());
    if (latencies.empty()) {
        state.SkipWithError("no latency measured");
        return;
    }
    const double median = latencies[latencies.size() / 2];
    const double p95 = latencies[latencies.size() * 95 / 100];
    state.counters["latency_median_ms"] = median;
    state.counters["latency_p95_ms"] = p95;
    fovea::bench::report("display latency at 10x, median (data time to paint)", median,
                         "60 Hz frame budget", 1000.0 / 60.0, "ms", fovea::bench::Better::Lower);
    fovea::bench::report("display latency at 10x, 95th percentile", p95, "60 Hz frame budget",
                         1000.0 / 60.0, "ms", fovea::bench::Better::Lower);
}
BENCHMARK(BM_DisplayLatency)->Iterations(300)->Unit(benchmark::kMillisecond)->UseRealTime();

FOVEA_BENCH_TIME("board frame at 1920x1080, demo at 10x (tick + paint)",
                 "BM_BoardFrame/min_time:2.000/real_time", "board without static caches",
                 "BM_BoardFrameNaive/min_time:2.000/real_time", "ms", 1e-6);
FOVEA_BENCH_TIME("board frame of 500 groups in edit mode at 1920x1080 (tick + paint)",
                 "BM_BoardFrame500EditMode/min_time:2.000/real_time",
                 "the same board outside edit mode", "BM_BoardFrame500/min_time:2.000/real_time",
                 "ms", 1e-6);
FOVEA_BENCH_TIME_TARGET("board frame of 500 groups in edit mode at 1920x1080, against its target",
                        "BM_BoardFrame500EditMode/min_time:2.000/real_time",
                        "target of issue #20 item 10", 8.0, "ms", 1e-6);
FOVEA_BENCH_TIME("board frame of 500 groups, camera turning (occlusion tested every frame)",
                 "BM_BoardFrame500Orbiting/min_time:2.000/real_time",
                 "the same frames without occlusion",
                 "BM_BoardFrame500OrbitingNoOcclusion/min_time:2.000/real_time", "ms", 1e-6);
FOVEA_BENCH_TIME("first frame after switching views, 500 groups over 5 views (tick + paint)",
                 "BM_ViewSwitch500/min_time:2.000/real_time", "one view of the 500 groups",
                 "BM_BoardFrame500/min_time:2.000/real_time", "ms", 1e-6);
FOVEA_BENCH_TIME("board frame with the context blurred, GUI thread (tick + paint)",
                 "BM_BoardFrameBlurred/min_time:2.000/real_time", "the board sharp",
                 "BM_BoardFrame/min_time:2.000/real_time", "ms", 1e-6);

}  // namespace
