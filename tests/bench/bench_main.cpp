#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <vector>

#include <fmt/format.h>

#include "tests/bench/bench.h"

namespace fovea::bench {

namespace {

std::vector<Comparison>& comparisons() {
    static std::vector<Comparison> all;
    return all;
}

std::filesystem::path results_path() {
    if (const char* env = std::getenv("FOVEA_BENCH_RESULTS")) return env;
    return FOVEA_BENCH_RESULTS_DEFAULT;
}

struct Measured {
    double items_per_second = 0;
    double ns_per_iteration = 0;
};

// Shows the usual console table and keeps each run's figures for the comparisons.
class CollectingReporter : public benchmark::ConsoleReporter {
  public:
    std::map<std::string, Measured> runs;
    void ReportRuns(const std::vector<Run>& reports) override {
        ConsoleReporter::ReportRuns(reports);
        for (const auto& r : reports) {
            if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
            Measured m;
            m.ns_per_iteration = r.GetAdjustedRealTime() * multiplier(r.time_unit);
            if (auto it = r.counters.find("items_per_second"); it != r.counters.end())
                m.items_per_second = it->second;
            runs[r.benchmark_name()] = m;
        }
    }

  private:
    static double multiplier(benchmark::TimeUnit unit) {
        switch (unit) {
            case benchmark::kNanosecond:
                return 1.0;
            case benchmark::kMicrosecond:
                return 1e3;
            case benchmark::kMillisecond:
                return 1e6;
            case benchmark::kSecond:
                return 1e9;
        }
        return 1.0;
    }
};

}  // namespace

bool register_comparison(Comparison c) {
    comparisons().push_back(std::move(c));
    return true;
}

void report(std::string_view metric, double ours, std::string_view peer, double peer_value,
            std::string_view unit, Better better) {
    const auto path = results_path();
    std::filesystem::create_directories(path.parent_path());
    const bool fresh = !std::filesystem::exists(path);
    std::FILE* f = std::fopen(path.c_str(), "a");
    if (!f) {
        fmt::print(stderr, "bench: cannot append to {}\n", path.string());
        return;
    }
    if (fresh) fmt::print(f, "metric\tours\tpeer\tpeer_value\tunit\tratio\n");
    const double ratio = better == Better::Higher ? ours / peer_value : peer_value / ours;
    fmt::print(f, "{}\t{:.4g}\t{}\t{:.4g}\t{}\t{:.3g}\n", metric, ours, peer, peer_value, unit,
               ratio);
    std::fclose(f);
}

}  // namespace fovea::bench

int main(int argc, char** argv) {
    using namespace fovea::bench;
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
    CollectingReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    int missing = 0;
    for (const auto& c : comparisons()) {
        const auto ours = reporter.runs.find(c.ours_benchmark);
        if (c.peer_benchmark.empty() && ours != reporter.runs.end()) {  // against a target
            report(c.metric, ours->second.ns_per_iteration * c.scale, c.peer, c.target, c.unit,
                   Better::Lower);
            continue;
        }
        const auto peer = reporter.runs.find(c.peer_benchmark);
        if (ours == reporter.runs.end() || peer == reporter.runs.end()) {
            fmt::print(stderr, "bench: no result for '{}' or '{}'\n", c.ours_benchmark,
                       c.peer_benchmark);
            ++missing;
            continue;
        }
        if (c.kind == Comparison::Kind::Rate)
            report(c.metric, ours->second.items_per_second * c.scale, c.peer,
                   peer->second.items_per_second * c.scale, c.unit, Better::Higher);
        else
            report(c.metric, ours->second.ns_per_iteration * c.scale, c.peer,
                   peer->second.ns_per_iteration * c.scale, c.unit, Better::Lower);
    }
    benchmark::Shutdown();
    return missing == 0 ? 0 : 1;
}
