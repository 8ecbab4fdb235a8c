// The recorder's cost per frame (candump -l lines, buffered whole-line write(2), default
// 1 s flush policy) against the way candump -l itself logs: one snprintf-formatted line
// per frame through stdio (can-utils candump.c: fprintf of sprint_canframe's text).
// Both write the same frames to a file in the temp folder; frames/s.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <random>
#include <vector>

#include "adapters/can/recorder.h"
#include "tests/bench/bench.h"

namespace {

namespace fs = std::filesystem;
using fovea::adapters::can::CanFrame;

// A saturated 500 kbit/s bus: about 4,000 frames/s of 8 bytes; times 1/4000 s apart.
std::vector<CanFrame> frames() {
    std::vector<CanFrame> out(1 << 16);
    std::mt19937 rng(7);
    std::int64_t t = 1'714'557'600'000'000'000;
    for (auto& f : out) {
        f.t_ns = t += 250'000;
        f.id = rng() & 0x7FF;
        f.len = 8;
        for (int i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(rng());
    }
    return out;
}

fs::path bench_dir() {
    const fs::path d =
        fs::temp_directory_path() / ("fovea-recorder-bench-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

void BM_Recorder(benchmark::State& state) {
    const auto input = frames();
    const fs::path dir = bench_dir();
    std::size_t n = 0;
    {
        fovea::adapters::can::Recorder recorder({.dir = dir, .bus = "bench", .interface = "can0"});
        for (auto _ : state) {
            const CanFrame& f = input[n++ & (input.size() - 1)];
            recorder.frame(f);
            if ((n & 63) == 0) recorder.poll(f.t_ns);  // as the bus thread does per batch
        }
        recorder.close(0);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(n));
    fs::remove_all(dir);
}
BENCHMARK(BM_Recorder);

void BM_CandumpStyleFprintf(benchmark::State& state) {
    const auto input = frames();
    const fs::path dir = bench_dir();
    std::FILE* out = std::fopen((dir / "candump.log").c_str(), "w");
    std::size_t n = 0;
    char frame_text[200];
    for (auto _ : state) {
        const CanFrame& f = input[n++ & (input.size() - 1)];
        int len = std::snprintf(frame_text, sizeof frame_text, "%03X#", f.id);
        for (int i = 0; i < f.len; ++i)
            len +=
                std::snprintf(frame_text + len, sizeof frame_text - static_cast<std::size_t>(len),
                              "%02X", f.data[i]);
        std::fprintf(out, "(%010" PRId64 ".%06" PRId64 ") %s %s\n", f.t_ns / 1'000'000'000,
                     f.t_ns % 1'000'000'000 / 1000, "can0", frame_text);
    }
    std::fclose(out);
    state.SetItemsProcessed(static_cast<std::int64_t>(n));
    fs::remove_all(dir);
}
BENCHMARK(BM_CandumpStyleFprintf);

FOVEA_BENCH_RATE("recorder: candump lines to a file", "BM_Recorder",
                 "candump-style fprintf per line", "BM_CandumpStyleFprintf", "Mframes/s", 1e-6);

}  // namespace
