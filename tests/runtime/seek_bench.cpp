// A seek in a 1 GB log with the state rebuilt (issue #21 items 2 and 10): the demo
// project replays the generated 1 GB candump log (tests/bench/big_candump_log.h) once
// straight through, taking an engine checkpoint every 10 s of data time
// (runtime/checkpoint.h); then 100 seeks to random times each build a fresh session,
// restore the latest checkpoint at or before the target, resume the log from its index
// and play at full speed up to the target (the engine at the target: alarms, DOI and
// rings as a straight replay has them). The peer is playing from the log's start to the
// same targets, as the window did before checkpoints: the straight replay's wall time
// when its engine reached each target. p50 and p99 of both.
// Then `fovea replay --from T --to T+10s` near the end of the same log as a user runs it,
// with the checkpoints `fovea index --project` kept (runtime/checkpoint_file.h) and without
// them (the peer: the full fast-forward from the start); both write the same rows. And
// the window's seek from that file, against the 100 ms.

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "adapters/can/log_index_file.h"
#include "runtime/app/replay_checkpoints.h"
#include "runtime/app/replay_setup.h"
#include "runtime/authoring/generated_board.h"
#include "runtime/checkpoint.h"
#include "runtime/checkpoint_file.h"
#include "tests/bench/bench.h"
#include "tests/bench/big_candump_log.h"
#include "tests/support/command.h"

namespace {

using namespace fovea;
using Clock = std::chrono::steady_clock;
constexpr std::int64_t kSecond = 1'000'000'000;

runtime::Project demo_project() {
    auto project =
        runtime::load_project(std::filesystem::path(FOVEA_SOURCE_DIR) / "models/demo/demo.toml");
    if (!project || !runtime::authoring::complete_board(*project)) std::abort();
    return std::move(*project);
}

// Notes the wall time since the replay's start at each whole second of data time.
class WallTimes final : public runtime::EngineObserver {
  public:
    void on_time(std::int64_t t_ns) override {
        if (t_ns < next_) return;
        at.emplace_back(t_ns,
                        std::chrono::duration<double, std::milli>(Clock::now() - start).count());
        next_ = (t_ns / kSecond + 1) * kSecond;
    }
    // The wall time when data time first reached t_ns.
    double ms_at(std::int64_t t_ns) const {
        const auto it = std::lower_bound(at.begin(), at.end(), t_ns,
                                         [](const auto& a, std::int64_t t) { return a.first < t; });
        return it == at.end() ? at.back().second : it->second;
    }
    Clock::time_point start = Clock::now();
    std::vector<std::pair<std::int64_t, double>> at;

  private:
    std::int64_t next_ = std::numeric_limits<std::int64_t>::min();
};

double percentile(std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

// One seek as the window makes it: a fresh session of `project` on `logs`, `checkpoint`
// restored, the logs resumed from their index there and played at full speed up to
// `target`; the milliseconds from `began` until its engine is at the target.
double seek(const runtime::Project& project, const runtime::app::ReplayLogs& logs,
            const adapters::can::LogIndex& index, const runtime::Checkpoint& checkpoint,
            std::int64_t target, Clock::time_point began) {
    runtime::app::ReplayLogs resumed = logs;
    resumed.resume = adapters::can::LogResume{checkpoint.t_ns, {index}};
    auto pacer =
        std::make_shared<adapters::replay::ReplayPacer>(adapters::replay::ReplayPacer::kFullSpeed);
    pacer->pause_at(target);
    auto replay = runtime::app::make_replay(project, resumed, pacer);
    if (!replay) std::abort();
    runtime::Session& session = *replay->session;
    runtime::restore_checkpoint(session, checkpoint);
    std::atomic<bool> paused{false};
    pacer->on_pause([&] {
        paused = true;
        session.wake();
    });
    session.start();
    session.wait_finished(Clock::time_point::max(), [&] { return paused.load(); });
    while (session.engine_stats().data_time_ns < target) std::this_thread::yield();
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - began).count();
    session.stop();
    return ms;
}

void BM_SeekWithCheckpoints(benchmark::State& state) {
    const std::string& log = bench::big_candump_log();
    const runtime::Project project = demo_project();
    auto kept = adapters::can::load_or_build_index(log);
    if (!kept) std::abort();
    const adapters::can::LogIndex& index = kept->index;
    runtime::app::ReplayLogs logs;
    logs.can_logs = {log};

    // The straight replay: checkpoints, and the wall time to every second of data.
    auto straight = runtime::app::make_replay(project, logs, nullptr);
    if (!straight) std::abort();
    // The board's traces (the demo's [[group]] history, 10 s) in each checkpoint; the
    // overview's minute of sparklines would take six times the memory.
    runtime::Checkpointer checkpointer(
        *straight->session,
        {.every_ns = 10 * kSecond, .history_ns = 10 * kSecond, .max_count = 1 << 16});
    WallTimes wall;
    straight->session->engine().add_observer(checkpointer);
    straight->session->engine().add_observer(wall);
    wall.start = Clock::now();
    straight->session->start();
    straight->session->wait_finished();
    straight->session->stop();

    std::mt19937_64 rng(21);
    std::vector<double> seek_ms, from_start_ms;
    for (auto _ : state) {
        for (int i = 0; i < 100; ++i) {
            const std::int64_t target =
                index.first_t_ns +
                static_cast<std::int64_t>(
                    rng() % static_cast<std::uint64_t>(index.last_t_ns - index.first_t_ns));
            const auto began = Clock::now();
            const auto checkpoint = checkpointer.at_or_before(target);
            if (!checkpoint) continue;  // before the first tick: nothing to rebuild
            seek_ms.push_back(seek(project, logs, index, *checkpoint, target, began));
            from_start_ms.push_back(wall.ms_at(target));
        }
    }
    const double p50 = percentile(seek_ms, 0.5), p99 = percentile(seek_ms, 0.99);
    bench::report("replay seek p50, 1 GB candump (state from a checkpoint)", p50,
                  "replay from the start to the target", percentile(from_start_ms, 0.5), "ms",
                  bench::Better::Lower);
    bench::report("replay seek p99, 1 GB candump (state from a checkpoint)", p99,
                  "replay from the start to the target", percentile(from_start_ms, 0.99), "ms",
                  bench::Better::Lower);
    state.counters["p50_ms"] = p50;
    state.counters["p99_ms"] = p99;
    state.counters["checkpoints"] = static_cast<double>(checkpointer.size());
    state.counters["straight_s"] = wall.at.back().second * 1e-3;
    // What the checkpoints cost in memory, roughly: the process's peak, log pages aside.
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    state.counters["max_rss_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
}
BENCHMARK(BM_SeekWithCheckpoints)->Iterations(1)->Unit(benchmark::kMillisecond);

double wall_ms(const std::string& command, std::string& output) {
    const auto began = Clock::now();
    const auto result = fovea::testing::run_command(command);
    output = result.output;
    if (result.exit_code != 0) {
        std::fprintf(stderr, "%s\n%s\n", command.c_str(), result.output.c_str());
        std::abort();
    }
    return std::chrono::duration<double, std::milli>(Clock::now() - began).count();
}

void BM_ReplayFromKeptCheckpoint(benchmark::State& state) {
    const std::string& log = bench::big_candump_log();
    auto kept = adapters::can::load_or_build_index(log);
    if (!kept) std::abort();
    const std::string fovea = FOVEA_BIN;
    const std::string demo = std::string(FOVEA_SOURCE_DIR) + "/models/demo/demo.toml";
    std::string output;
    const double index_ms = wall_ms(fovea + " index --project " + demo + " " + log, output);
    const std::int64_t from_s = (kept->index.last_t_ns - kept->index.first_t_ns) / kSecond - 60;
    const std::filesystem::path dir = std::filesystem::path(FOVEA_BENCH_DIR) / "replay_from";
    std::filesystem::create_directories(dir);
    const auto replay = [&](const std::string& csv) {
        return fmt::format(
            "{} replay {} --log {} --headless --speed max --from {}s --to {}s "
            "--alarms {}",
            fovea, demo, log, from_s, from_s + 10, (dir / csv).string());
    };
    double with_ms = 0, without_ms = 0;
    for (auto _ : state) {
        with_ms = wall_ms(replay("kept.csv"), output);
        if (output.find("from the kept checkpoint") == std::string::npos) std::abort();
        const auto file = runtime::checkpoints_beside(log);
        std::filesystem::rename(file, file.string() + ".aside");
        without_ms = wall_ms(replay("full.csv"), output);
        std::filesystem::rename(file.string() + ".aside", file);
    }
    const auto text = [&](const char* csv) {
        std::ifstream in(dir / csv);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    if (text("kept.csv") != text("full.csv")) std::abort();  // the same rows either way
    bench::report("replay --from near the end, 1 GB candump (from a kept checkpoint)", with_ms,
                  "replay --from fast-forwarding from the start", without_ms, "ms",
                  bench::Better::Lower);
    state.counters["with_ms"] = with_ms;
    state.counters["without_ms"] = without_ms;
    state.counters["index_project_s"] = index_ms * 1e-3;
    state.counters["file_mb"] =
        static_cast<double>(std::filesystem::file_size(runtime::checkpoints_beside(log))) / 1e6;
}
BENCHMARK(BM_ReplayFromKeptCheckpoint)->Iterations(1)->Unit(benchmark::kMillisecond);

// A window's seek from the kept file (the one `fovea index --project` wrote above): 100
// random targets, each a fresh session restored from the latest kept checkpoint at least
// the history window (the demo's minute of sparklines) before it, since a kept checkpoint
// holds no ring history, then played to the target; against the 100 ms.
void BM_SeekFromKeptCheckpoints(benchmark::State& state) {
    const std::string& log = bench::big_candump_log();
    auto kept = adapters::can::load_or_build_index(log);
    if (!kept) std::abort();
    const adapters::can::LogIndex& index = kept->index;
    auto opened =
        runtime::Session::open(std::filesystem::path(FOVEA_SOURCE_DIR) / "models/demo/demo.toml",
                               {.sources_from_logs = true});
    if (!opened) std::abort();
    const runtime::Project project = (*opened)->project();
    runtime::app::ReplayLogs logs;
    logs.can_logs = {log};
    const auto key = runtime::app::replay_key(project, logs);
    auto fresh = runtime::app::make_replay(project, logs, nullptr);
    if (!key || !fresh) std::abort();
    const auto read_began = Clock::now();
    const auto read = runtime::read_checkpoints(log, *key, *fresh->session);
    const double read_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - read_began).count();
    if (!read.kept) std::abort();  // BM_ReplayFromKeptCheckpoint keeps them first
    const auto& all = read.kept->checkpoints;
    const std::int64_t before = runtime::history_window(project);

    std::mt19937_64 rng(21);
    std::vector<double> seek_ms;
    for (auto _ : state) {
        for (int i = 0; i < 100; ++i) {
            const std::int64_t target =
                index.first_t_ns + before +
                static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(
                                                      index.last_t_ns - index.first_t_ns - before));
            const auto began = Clock::now();
            const auto after = std::upper_bound(
                all.begin(), all.end(), target - before,
                [](std::int64_t t, const runtime::Checkpoint& c) { return t < c.t_ns; });
            if (after == all.begin()) continue;
            const runtime::Checkpoint& checkpoint = *std::prev(after);
            seek_ms.push_back(seek(project, logs, index, checkpoint, target, began));
        }
    }
    const double p50 = percentile(seek_ms, 0.5), p99 = percentile(seek_ms, 0.99);
    bench::report("replay seek p50, 1 GB candump (state from the kept checkpoint file)", p50,
                  "the issue's goal", 100, "ms", bench::Better::Lower);
    bench::report("replay seek p99, 1 GB candump (state from the kept checkpoint file)", p99,
                  "the issue's goal", 100, "ms", bench::Better::Lower);
    state.counters["p50_ms"] = p50;
    state.counters["p99_ms"] = p99;
    state.counters["read_file_ms"] = read_ms;
    state.counters["checkpoints"] = static_cast<double>(all.size());
}
BENCHMARK(BM_SeekFromKeptCheckpoints)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
