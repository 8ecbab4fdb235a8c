// Alarm evaluation throughput: one 240 s cycle of the demo vehicle (about 380,000
// samples) through the alarm engine with the demo project's rules, indexed by signal
// (each sample evaluates only the rules that watch it) against the naive baseline that
// evaluates every rule on every sample, in the same run. Both must journal the same.
// A second pair scales the rule set up (a hi and a lo alarm on every signal) to show
// how the two grow with the number of rules.

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "adapters/sim/demo_vehicle.h"
#include "runtime/alarms/alarm_engine.h"
#include "runtime/project.h"
#include "tests/bench/bench.h"

namespace {

using namespace fovea;
constexpr std::int64_t kTick = 10'000'000;

struct Demo {
    runtime::Project project;
    models::SignalRegistry registry;
    std::vector<models::Sample> samples;
};

const Demo& demo() {
    static const Demo d = [] {
        Demo out;
        auto p = runtime::load_project(std::filesystem::path(FOVEA_SOURCE_DIR) /
                                       "models/demo/demo.toml");
        if (!p) std::abort();
        out.project = std::move(*p);
        std::vector<models::SignalId> ids;
        for (const auto& s : adapters::sim::demo_signals())
            ids.push_back(*out.registry.add(
                {std::string(s.name), std::string(s.unit), s.min, s.max, "vehicle", s.period_ns}));
        adapters::sim::DemoVehicle vehicle(ids, 1);
        vehicle.generate(240'000'000'000, out.samples);
        return out;
    }();
    return d;
}

// The demo's rules plus, when `scaled`, a hi and a lo alarm on every signal.
std::vector<runtime::alarms::AlarmConfig> rules_for(bool scaled) {
    auto rules = demo().project.alarms;
    if (!scaled) return rules;
    for (const auto& info : demo().registry.all()) {
        for (auto kind : {runtime::alarms::AlarmKind::Hi, runtime::alarms::AlarmKind::Lo}) {
            runtime::alarms::AlarmConfig a;
            a.name = info.name + (kind == runtime::alarms::AlarmKind::Hi ? ".hi" : ".lo");
            a.kind = kind;
            a.signals = {info.name};
            const double span = std::isfinite(info.max - info.min) ? info.max - info.min : 100.0;
            a.limit = kind == runtime::alarms::AlarmKind::Hi ? info.max - 0.05 * span
                                                             : info.min + 0.05 * span;
            a.deadband = 0.01 * span;
            a.on_delay_ns = 500'000'000;
            rules.push_back(std::move(a));
        }
    }
    return rules;
}

struct Count final : runtime::alarms::JournalListener {
    std::uint64_t rows = 0;
    void on_journal(const runtime::alarms::JournalEntry&) override { ++rows; }
};

// Feeds the cycle as the engine would: batches of samples, a time callback per tick.
std::uint64_t run_once(const std::vector<runtime::alarms::AlarmConfig>& configs, bool indexed) {
    const Demo& d = demo();
    auto rules = runtime::alarms::compile_rules(configs, d.registry);
    runtime::alarms::AlarmEngine engine(std::move(*rules), d.project.alarm_settings,
                                        d.registry.size(), {}, {.index_by_signal = indexed});
    Count count;
    engine.add_listener(count);
    std::size_t i = 0;
    std::int64_t next_tick = kTick;
    while (i < d.samples.size()) {
        std::size_t end = i;
        while (end < d.samples.size() && d.samples[end].t_ns < next_tick) ++end;
        engine.on_samples(std::span(d.samples).subspan(i, end - i));
        engine.on_time(next_tick);
        next_tick += kTick;
        i = end;
    }
    return count.rows;
}

void run_benchmark(benchmark::State& state, bool scaled, bool indexed) {
    const auto configs = rules_for(scaled);
    const std::uint64_t expected = run_once(configs, true);
    std::uint64_t rows = 0;
    for (auto _ : state) rows = run_once(configs, indexed);
    if (rows != expected)
        state.SkipWithError("the naive and the indexed engine journal differently");
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(demo().samples.size()));
    state.counters["rules"] = static_cast<double>(configs.size());
    state.counters["journal_rows"] = static_cast<double>(rows);
}

void BM_AlarmIndexed(benchmark::State& s) {
    run_benchmark(s, false, true);
}
void BM_AlarmNaive(benchmark::State& s) {
    run_benchmark(s, false, false);
}
void BM_AlarmIndexedManyRules(benchmark::State& s) {
    run_benchmark(s, true, true);
}
void BM_AlarmNaiveManyRules(benchmark::State& s) {
    run_benchmark(s, true, false);
}
BENCHMARK(BM_AlarmIndexed)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AlarmNaive)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AlarmIndexedManyRules)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AlarmNaiveManyRules)->UseRealTime()->Unit(benchmark::kMillisecond);

FOVEA_BENCH_RATE("alarm evaluation, demo rules", "BM_AlarmIndexed/real_time",
                 "every rule on every sample", "BM_AlarmNaive/real_time", "Msamples/s", 1e-6);
FOVEA_BENCH_RATE("alarm evaluation, demo + hi/lo on every signal",
                 "BM_AlarmIndexedManyRules/real_time", "every rule on every sample",
                 "BM_AlarmNaiveManyRules/real_time", "Msamples/s", 1e-6);

}  // namespace
