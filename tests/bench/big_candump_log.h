#pragma once
// The generated 1 GB candump log of the seek benchmarks (log_index_bench, seek_bench):
// ten minutes of the demo vehicle's bus, repeated with times shifted on until the log
// holds 1 GB, written into FOVEA_BENCH_DIR once and reused while it is there.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "adapters/can/candump.h"
#include "adapters/sim/demo_can.h"

namespace fovea::bench {

inline constexpr std::int64_t kBigLogStart = 1'700'000'000'000'000'000;
inline constexpr std::uint64_t kBigLogBytes = std::uint64_t{1} << 30;

inline const std::string& big_candump_log() {
    namespace can = fovea::adapters::can;
    namespace sim = fovea::adapters::sim;
    static const std::string path = [] {
        const std::filesystem::path file = std::filesystem::path(FOVEA_BENCH_DIR) / "seek_1g.log";
        std::error_code ec;
        if (const auto size = std::filesystem::file_size(file, ec); !ec && size >= kBigLogBytes)
            return file.string();
        std::filesystem::create_directories(file.parent_path());
        fovea::models::Diagnostics d;
        auto link = sim::DemoCanLink::create(*sim::load_sim_dbc({}, d));
        std::vector<fovea::models::SignalId> ids(sim::demo_signals().size());
        for (std::size_t i = 0; i < ids.size(); ++i)
            ids[i] = static_cast<fovea::models::SignalId>(i);
        sim::DemoVehicle vehicle(ids, 1, kBigLogStart);
        std::vector<std::vector<can::CanFrame>> seconds;
        std::vector<fovea::models::Sample> samples;
        for (int second = 1; second <= 600; ++second) {
            samples.clear();
            seconds.emplace_back();
            vehicle.generate(kBigLogStart + second * 1'000'000'000LL, samples);
            (*link)->encode(samples, seconds.back());
        }
        std::FILE* f = std::fopen(file.c_str(), "wb");
        if (!f) std::abort();
        can::CandumpWriter writer(f);
        std::uint64_t bytes = 0;
        for (std::int64_t shift = 0; bytes < kBigLogBytes; shift += 600'000'000'000) {
            for (const auto& second : seconds)
                for (can::CanFrame fr : second) {
                    fr.t_ns += shift;
                    writer.write(fr, "vcan0");
                }
            writer.flush();
            bytes = static_cast<std::uint64_t>(std::ftell(f));
        }
        std::fclose(f);
        return file.string();
    }();
    return path;
}

}  // namespace fovea::bench
