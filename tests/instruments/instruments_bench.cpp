// A board of 1,000 mixed instruments at 1920 x 1080, one frame per iteration, on one
// core (QPainter's raster engine). Ours: static layers, history marks, discs and glyphs
// cached per instrument, and only instruments whose picture changes are repainted
// (dirty rectangles; also measured with every instrument repainted). Baseline: the
// naive loop, every instrument fully redrawn (static parts included, no cache of any
// kind) every frame.
// Both run the same painters on the same inputs, with every value changing per frame
// and with 10% of the values changing.

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include <QGuiApplication>
#include <QImage>
#include <QPainter>

#include "instruments/instrument.h"
#include "tests/bench/bench.h"

namespace {

namespace in = fovea::instruments;
using fovea::models::Sample;

constexpr int kWidth = 1920, kHeight = 1080, kColumns = 40, kRows = 25;  // 1,000 cells of 48 x 43
constexpr std::int64_t kFrameNs = 16'666'667;                            // 60 Hz
constexpr std::size_t kHistory = 600;                                    // 10 s of samples at 60 Hz

void ensure_app() {
    static int argc = 1;
    static char name[] = "instruments_bench";
    static char* argv[] = {name, nullptr};
    static auto app = std::make_unique<QGuiApplication>(argc, argv);
}

// One source's input and its recent samples (a sliding window, oldest first).
struct Source {
    std::vector<Sample> buffer;
    std::size_t begin = 0;
    in::SourceInput input;
    void push(std::int64_t t, double v) {
        if (buffer.size() == buffer.capacity()) {  // compact the window to the front
            buffer.erase(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(begin));
            begin = 0;
        }
        buffer.push_back({t, v, 0, {}});
        if (buffer.size() - begin > kHistory) ++begin;
        input.value = v;
        input.history = std::span<const Sample>(buffer.data() + begin, buffer.size() - begin);
    }
};

struct Board {
    std::vector<in::Instrument> instruments;
    std::vector<QRectF> cells;
    std::vector<std::vector<Source>> sources;  // per instrument
    std::vector<in::SourceInput> scratch;
    std::mt19937 rng{7};
    std::int64_t now = 1'000'000'000'000;

    explicit Board(bool cached) {
        const double cw = static_cast<double>(kWidth) / kColumns,
                     ch = static_cast<double>(kHeight) / kRows;
        for (int i = 0; i < kColumns * kRows; ++i) {
            instruments.emplace_back(make_spec(i));
            instruments.back().set_static_cache(cached);
            cells.emplace_back((i % kColumns) * cw, (i / kColumns) * ch, cw - 1, ch - 1);
            sources.emplace_back(instruments.back().spec().sources.size());
            for (Source& s : sources.back()) {
                s.buffer.reserve(4 * kHistory);
                for (std::size_t k = 0; k < kHistory; ++k)
                    s.push(now - static_cast<std::int64_t>(kHistory - k) * kFrameNs, value());
            }
        }
    }

    double value() { return std::uniform_real_distribution<double>(5, 95)(rng); }

    // The mix of a process board: mostly numerics, bars and gauges, half of the bars and
    // gauges with history encoding, some LEDs, a few multi-instruments and traces.
    static in::InstrumentSpec make_spec(int i) {
        in::InstrumentSpec s;
        s.caption = "Signal " + std::to_string(i);
        s.sources = {{"a", "kPa", 0, 100}};
        s.valid = {2, 98, ""};
        const int m = i % 20;
        s.options.history_ns = (m % 2 == 0) ? 10'000'000'000 : 0;
        if (m < 5)
            s.kind = in::Kind::Numeric;
        else if (m < 9)
            s.kind = in::Kind::Bar;
        else if (m < 13)
            s.kind = in::Kind::Gauge;
        else if (m < 16)
            s.kind = in::Kind::Led;
        else if (m == 16) {
            s.kind = in::Kind::Text;
            s.options.intervals = {{50, "low", {}}, {INFINITY, "high", {}}};
        } else if (m == 17) {
            s.kind = in::Kind::Icon;
            s.options.intervals = {{33, "", in::Icon::TrafficGreen},
                                   {66, "", in::Icon::TrafficAmber},
                                   {INFINITY, "", in::Icon::TrafficRed}};
        } else if (m == 18) {
            s.kind = i % 40 == 18 ? in::Kind::MultiBar : in::Kind::MultiGauge;
            s.sources.assign(4, s.sources[0]);
        } else {
            s.kind = in::Kind::Trace;
            s.options.history_ns = 10'000'000'000;
            s.sources.push_back({"b", "rpm", 0, 100});
        }
        return s;
    }

    // Advances one frame: `percent` of the sources get a new sample.
    void update(int percent) {
        now += kFrameNs;
        for (auto& list : sources)
            for (Source& s : list)
                if (static_cast<int>(rng() % 100) < percent) s.push(now, value());
    }

    // Returns how many instruments were repainted.
    std::int64_t paint(QPainter& p, bool only_dirty) {
        std::int64_t painted = 0;
        for (std::size_t i = 0; i < instruments.size(); ++i) {
            scratch.clear();
            for (const Source& s : sources[i]) scratch.push_back(s.input);
            const in::FrameInput f{now, scratch};
            if (only_dirty && !instruments[i].needs_repaint(f)) continue;
            instruments[i].paint(p, cells[i], f);
            ++painted;
        }
        return painted;
    }
};

// ours: static caches on; only_dirty: skip instruments whose picture would not change.
void run(benchmark::State& state, bool ours, int percent, bool only_dirty) {
    ensure_app();
    QImage screen(kWidth, kHeight, QImage::Format_RGB32);
    screen.fill(Qt::black);
    Board board(ours);
    {  // the first frame paints everything in both cases (and fills ours' caches)
        QPainter p(&screen);
        board.paint(p, false);
    }
    std::int64_t repainted = 0, frames = 0;
    for (auto _ : state) {
        state.PauseTiming();
        board.update(percent);
        state.ResumeTiming();
        QPainter p(&screen);
        repainted += board.paint(p, only_dirty);
        p.end();
        benchmark::DoNotOptimize(screen.constBits());
        ++frames;
    }
    state.counters["repainted_per_frame"] =
        frames ? static_cast<double>(repainted) / static_cast<double>(frames) : 0.0;
}

void BM_BoardCachedDirtyAll(benchmark::State& s) {
    run(s, true, 100, true);
}
void BM_BoardCachedEveryInstrument(benchmark::State& s) {
    run(s, true, 100, false);
}
void BM_BoardNaiveAll(benchmark::State& s) {
    run(s, false, 100, false);
}
void BM_BoardCachedDirtyTenth(benchmark::State& s) {
    run(s, true, 10, true);
}
void BM_BoardNaiveTenth(benchmark::State& s) {
    run(s, false, 10, false);
}

BENCHMARK(BM_BoardCachedDirtyAll)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BoardCachedEveryInstrument)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BoardNaiveAll)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BoardCachedDirtyTenth)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BoardNaiveTenth)->Unit(benchmark::kMillisecond)->UseRealTime();

FOVEA_BENCH_TIME("instrument board 1000 @1080p, all values change",
                 "BM_BoardCachedDirtyAll/real_time", "naive repaint-everything",
                 "BM_BoardNaiveAll/real_time", "ms/frame", 1e-6);
// The same frames with the dirty check off: every instrument repainted from its caches.
FOVEA_BENCH_TIME("instrument board 1000 @1080p, all change, all repainted",
                 "BM_BoardCachedEveryInstrument/real_time", "naive repaint-everything",
                 "BM_BoardNaiveAll/real_time", "ms/frame", 1e-6);
FOVEA_BENCH_TIME("instrument board 1000 @1080p, 10% change", "BM_BoardCachedDirtyTenth/real_time",
                 "naive repaint-everything", "BM_BoardNaiveTenth/real_time", "ms/frame", 1e-6);

}  // namespace
