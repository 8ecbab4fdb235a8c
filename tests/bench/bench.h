#pragma once
// Benchmarks report side by side: ours against a peer (another library, tool or a
// naive baseline) measured in the same run. Each comparison becomes one row of
// build/bench/results.tsv: metric, ours, peer, peer_value, unit, ratio, where ratio
// is how many times better ours is (above 1: ahead), whichever way the unit runs.
//
// Link fovea_bench_main (it provides main()), write Google Benchmarks as usual, and
// declare the pairs:
//   FOVEA_BENCH_RATE("ring append", "BM_RingPush", "locked circular_buffer",
//                    "BM_LockedPush", "Msamples/s", 1e-6);
// Rates come from the benchmarks' items_per_second, times from real time per iteration.
// FOVEA_BENCH_TIME_TARGET puts a fixed target in the peer's place.

#include <string>
#include <string_view>

namespace fovea::bench {

enum class Better { Higher, Lower };

// Appends one row directly (for peers measured outside Google Benchmark).
void report(std::string_view metric, double ours, std::string_view peer, double peer_value,
            std::string_view unit, Better better);

struct Comparison {
    std::string metric, ours_benchmark, peer, peer_benchmark, unit;
    enum class Kind { Rate, Time } kind;
    double scale;       // Rate: multiplies items/s; Time: multiplies ns per iteration
    double target = 0;  // peer_benchmark empty: the peer is this fixed target (in `unit`)
};
bool register_comparison(Comparison c);

}  // namespace fovea::bench

#define FOVEA_BENCH_CONCAT2(a, b) a##b
#define FOVEA_BENCH_CONCAT(a, b) FOVEA_BENCH_CONCAT2(a, b)
#define FOVEA_BENCH_RATE(metric, ours, peer, peer_bm, unit, scale)     \
    static const bool FOVEA_BENCH_CONCAT(fovea_bench_cmp_, __LINE__) = \
        ::fovea::bench::register_comparison(                           \
            {metric, ours, peer, peer_bm, unit, ::fovea::bench::Comparison::Kind::Rate, scale})
// A time against a fixed target rather than a peer benchmark (an issue's budget):
//   FOVEA_BENCH_TIME_TARGET("edit-mode frame", "BM_Frame", "target of #20", 8.0, "ms", 1e-6);
#define FOVEA_BENCH_TIME_TARGET(metric, ours, target_label, target_value, unit, scale)      \
    static const bool FOVEA_BENCH_CONCAT(fovea_bench_cmp_, __LINE__) =                      \
        ::fovea::bench::register_comparison({metric, ours, target_label, "", unit,          \
                                             ::fovea::bench::Comparison::Kind::Time, scale, \
                                             target_value})
#define FOVEA_BENCH_TIME(metric, ours, peer, peer_bm, unit, scale)     \
    static const bool FOVEA_BENCH_CONCAT(fovea_bench_cmp_, __LINE__) = \
        ::fovea::bench::register_comparison(                           \
            {metric, ours, peer, peer_bm, unit, ::fovea::bench::Comparison::Kind::Time, scale})
