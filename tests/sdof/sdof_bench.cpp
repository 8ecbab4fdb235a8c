// make bench: the SDOF compositor against OpenCV 4.6 on the same input, in the same
// run. The scene is the overview at 1920 x 1080: 300 tiles of 92 x 68 pixels on a
// 20 x 15 grid, a quarter sharp and the rest blurred by 2 to 16 pixels. Ours draws it
// with one compositor on 2 threads; the peers blur each tile on its own (padded by
// its blur, GaussianBlur with the same spread, or boxFilter of size b) and copy it
// into the frame, with OpenCV allowed 2 threads as well.

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "instruments/sdof/box_filter.h"
#include "instruments/sdof/compositor.h"
#include "tests/bench/bench.h"

namespace fovea::instruments::sdof {
namespace {

constexpr int kWidth = 1920, kHeight = 1080, kColumns = 20, kRows = 15;

struct Scene {
    std::vector<RgbaImage> tiles;
    std::vector<Layer> layers;
    Scene() {
        const int cell_w = kWidth / kColumns, cell_h = kHeight / kRows;
        for (int i = 0; i < kColumns * kRows; ++i) {
            RgbaImage t(cell_w - 4, cell_h - 4);
            for (int y = 0; y < t.height(); ++y)
                for (int x = 0; x < t.width(); ++x) {
                    std::uint8_t* p = t.at(x, y);
                    const bool ink =
                        y < 14
                            ? (x * 5 + y * 3 + i) % 7 < 3
                            : std::abs(y - 40 - static_cast<int>(12 * std::sin(x * 0.1 + i))) < 2;
                    p[0] = p[1] = p[2] = ink ? 220 : 44;
                    p[3] = 255;
                }
            tiles.push_back(std::move(t));
        }
        for (int i = 0; i < kColumns * kRows; ++i) {
            // A fixed mix: every fourth tile sharp, the others spread over [2, 16].
            const float b = i % 4 == 0 ? 0.0f : 2.0f + static_cast<float>((i * 37) % 57) * 0.25f;
            layers.push_back(
                {tiles[i].view(), (i % kColumns) * cell_w + 2, (i / kColumns) * cell_h + 2, b});
        }
    }
};

const Scene& scene() {
    static const Scene s;
    return s;
}

void BM_SdofOverview(benchmark::State& state) {
    const Scene& s = scene();
    RgbaImage frame(kWidth, kHeight);
    Compositor compositor({.threads = static_cast<int>(state.range(0))});
    CompositeStats stats;
    for (auto _ : state) {
        stats = compositor.composite(s.layers, frame.view());
        benchmark::DoNotOptimize(frame.at(0, 0));
    }
    state.counters["buffers"] = stats.buffers;
    state.counters["reduced"] = stats.reduced;
    state.counters["Mpx_filtered"] = static_cast<double>(stats.pixels_filtered) * 1e-6;
}
BENCHMARK(BM_SdofOverview)->Arg(2)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same without the reduced-resolution path: what it saves.
void BM_SdofOverviewFullResolution(benchmark::State& state) {
    const Scene& s = scene();
    RgbaImage frame(kWidth, kHeight);
    Compositor compositor({.threads = 2, .reduce_above = 0.0f});
    for (auto _ : state) {
        compositor.composite(s.layers, frame.view());
        benchmark::DoNotOptimize(frame.at(0, 0));
    }
}
BENCHMARK(BM_SdofOverviewFullResolution)->Unit(benchmark::kMillisecond)->UseRealTime();

cv::Mat as_mat(const RgbaImage& img) {
    return cv::Mat(img.height(), img.width(), CV_8UC4, const_cast<std::uint8_t*>(img.at(0, 0)));
}

// Each tile padded by its reach, blurred by `filter`, and copied into the frame.
template <class Filter>
void per_tile(benchmark::State& state, Filter filter) {
    cv::setNumThreads(2);
    const Scene& s = scene();
    RgbaImage frame(kWidth, kHeight);
    cv::Mat out = as_mat(frame), padded, blurred;
    const cv::Rect whole(0, 0, kWidth, kHeight);
    for (auto _ : state) {
        for (const Layer& l : s.layers) {
            const cv::Mat tile(l.pixels.height, l.pixels.width, CV_8UC4,
                               const_cast<std::uint8_t*>(l.pixels.pixels));
            if (l.blur <= 1.0f) {
                tile.copyTo(out(cv::Rect(l.x, l.y, l.pixels.width, l.pixels.height)));
                continue;
            }
            const int m =
                static_cast<int>(std::ceil(0.9 * l.blur)) + 1;  // what a blur of b reaches
            cv::copyMakeBorder(tile, padded, m, m, m, m, cv::BORDER_CONSTANT, cv::Scalar::all(0));
            filter(padded, blurred, l.blur);
            const cv::Rect dst = cv::Rect(l.x - m, l.y - m, padded.cols, padded.rows) & whole;
            blurred(cv::Rect(dst.x - (l.x - m), dst.y - (l.y - m), dst.width, dst.height))
                .copyTo(out(dst));
        }
        benchmark::DoNotOptimize(frame.at(0, 0));
    }
}

void BM_OpenCvGaussianBlurPerTile(benchmark::State& state) {
    per_tile(state, [](const cv::Mat& in, cv::Mat& out, float b) {
        // The spread of Fovea's b: the standard deviation of a box of size b.
        const double sigma = std::sqrt(BoxKernel::of_size(b).variance());
        const int k = 2 * static_cast<int>(std::ceil(3.0 * sigma)) + 1;
        cv::GaussianBlur(in, out, cv::Size(k, k), sigma, sigma, cv::BORDER_CONSTANT);
    });
}
BENCHMARK(BM_OpenCvGaussianBlurPerTile)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OpenCvBoxFilterPerTile(benchmark::State& state) {
    per_tile(state, [](const cv::Mat& in, cv::Mat& out, float b) {
        const int k = static_cast<int>(std::lround(b)) | 1;
        cv::boxFilter(in, out, -1, cv::Size(k, k), cv::Point(-1, -1), true, cv::BORDER_CONSTANT);
    });
}
BENCHMARK(BM_OpenCvBoxFilterPerTile)->Unit(benchmark::kMillisecond)->UseRealTime();

// One 21-pixel box over the whole frame: ours (one pass, 2 threads through the
// compositor) against boxFilter.
void BM_SdofBox21FullFrame(benchmark::State& state) {
    RgbaImage src(kWidth, kHeight), frame(kWidth, kHeight);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x)
            src.at(x, y)[0] = src.at(x, y)[3] = static_cast<std::uint8_t>(x ^ y);
    Compositor compositor({.threads = 2, .passes = 1, .reduce_above = 0.0f});
    const Layer layer{src.view(), 0, 0, 21.0f};
    for (auto _ : state) {
        compositor.composite(std::span(&layer, 1), frame.view());
        benchmark::DoNotOptimize(frame.at(0, 0));
    }
}
BENCHMARK(BM_SdofBox21FullFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OpenCvBox21FullFrame(benchmark::State& state) {
    cv::setNumThreads(2);
    RgbaImage src(kWidth, kHeight), frame(kWidth, kHeight);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x)
            src.at(x, y)[0] = src.at(x, y)[3] = static_cast<std::uint8_t>(x ^ y);
    cv::Mat in = as_mat(src), out = as_mat(frame);
    for (auto _ : state) {
        cv::boxFilter(in, out, -1, cv::Size(21, 21), cv::Point(-1, -1), true, cv::BORDER_CONSTANT);
        benchmark::DoNotOptimize(frame.at(0, 0));
    }
}
BENCHMARK(BM_OpenCvBox21FullFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// Constant cost per pixel: three passes over a 1080p layer at b = 3 and at b = 31
// (full resolution, one thread), against each other.
void BM_SdofFullFrameBlur(benchmark::State& state) {
    RgbaImage img(kWidth, kHeight);
    const float b = static_cast<float>(state.range(0));
    for (auto _ : state) {
        blur(img.view(), b, 3);
        benchmark::DoNotOptimize(img.at(0, 0));
    }
}
BENCHMARK(BM_SdofFullFrameBlur)->Arg(3)->Arg(31)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace fovea::instruments::sdof

FOVEA_BENCH_TIME("sdof overview 1080p, 300 tiles, 2 threads", "BM_SdofOverview/2/real_time",
                 "OpenCV GaussianBlur per tile", "BM_OpenCvGaussianBlurPerTile/real_time",
                 "ms/frame", 1e-6);
FOVEA_BENCH_TIME("sdof overview 1080p, 300 tiles, 2 threads", "BM_SdofOverview/2/real_time",
                 "OpenCV boxFilter per tile", "BM_OpenCvBoxFilterPerTile/real_time", "ms/frame",
                 1e-6);
FOVEA_BENCH_TIME("sdof overview 1080p, 300 tiles, reduced-resolution path",
                 "BM_SdofOverview/2/real_time", "ours at full resolution only",
                 "BM_SdofOverviewFullResolution/real_time", "ms/frame", 1e-6);
FOVEA_BENCH_TIME("sdof overview 1080p, 300 tiles, 2 threads vs 1", "BM_SdofOverview/2/real_time",
                 "ours on 1 thread", "BM_SdofOverview/1/real_time", "ms/frame", 1e-6);
FOVEA_BENCH_TIME("21-pixel box over 1080p RGBA, 2 threads", "BM_SdofBox21FullFrame/real_time",
                 "OpenCV boxFilter", "BM_OpenCvBox21FullFrame/real_time", "ms/frame", 1e-6);
FOVEA_BENCH_TIME("3-pass blur of 1080p, 1 thread, b = 31 (constant cost)",
                 "BM_SdofFullFrameBlur/31/real_time", "ours at b = 3",
                 "BM_SdofFullFrameBlur/3/real_time", "ms/frame", 1e-6);
