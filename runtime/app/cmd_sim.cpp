// fovea sim: the demo vehicle's scenario as a candump log, far faster than real time.

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>

#include <fmt/format.h>

#include "adapters/can/candump.h"
#include "adapters/sim/demo_can.h"
#include "adapters/sim/demo_vehicle.h"
#include "runtime/app/cli.h"
#include "runtime/duration.h"

namespace fovea::runtime::app {

namespace sim = adapters::sim;

namespace {

const CommandSpec kSim{
    "sim",
    "fovea sim [--for 240s] [--seed 1] [--dbc demo.dbc] [--interface vcan0] --out demo.log\n"
    "  Writes the demo vehicle's scenario (models/demo/demo.toml's bus) as the CAN frames of\n"
    "  the demo DBC, in candump -l form that canplayer replays and `fovea decode` reads.\n"
    "  Times start at 0. --out - writes to standard output.",
    {"for", "seed", "dbc", "interface", "out"},
    {}};

struct FileCloser {
    void operator()(std::FILE* f) const {
        if (f && f != stdout) std::fclose(f);
    }
};

}  // namespace

int cmd_sim(std::span<char* const> args) {
    const auto cl = parse_command_line(args, kSim);
    if (!cl) return kUsageError;
    if (cl->has("help")) {
        fmt::print("usage: {}\n", kSim.usage);
        return kOk;
    }
    const auto out_path = cl->value("out");
    if (!out_path || !cl->positional.empty()) {
        print_usage_error(kSim, out_path ? "unexpected argument" : "--out FILE is required");
        return kUsageError;
    }
    std::int64_t duration_ns = static_cast<std::int64_t>(sim::kCycleSeconds * 1e9);
    if (auto d = cl->value("for")) {
        const auto ns = runtime::parse_duration(*d);
        if (!ns || *ns <= 0) {
            print_usage_error(kSim,
                              fmt::format("--for \"{}\" is not a duration (try 180s, 10min)", *d));
            return kUsageError;
        }
        duration_ns = *ns;
    }
    std::uint64_t seed = 1;
    if (auto s = cl->value("seed")) {
        char* end = nullptr;
        seed = std::strtoull(s->c_str(), &end, 10);
        if (end == s->c_str() || *end != '\0') {
            print_usage_error(kSim, fmt::format("--seed \"{}\" is not a whole number", *s));
            return kUsageError;
        }
    }
    const std::string interface = cl->value("interface").value_or("vcan0");

    models::Diagnostics diagnostics;
    auto db = sim::load_sim_dbc(cl->value("dbc").value_or(""), diagnostics);
    fmt::print(stderr, "{}", diagnostics.str());
    if (!db || diagnostics.has_errors()) return kInputError;
    auto link = sim::DemoCanLink::create(std::move(*db));
    if (!link) {
        fmt::print(stderr, "{}\n", link.error().str());
        return kInputError;
    }
    std::unique_ptr<std::FILE, FileCloser> file(
        *out_path == "-" ? stdout : std::fopen(out_path->c_str(), "wb"));
    if (!file) {
        fmt::print(stderr, "fovea sim: cannot write '{}': {}\n", *out_path, std::strerror(errno));
        return kInputError;
    }
    const auto wall_start = std::chrono::steady_clock::now();
    std::vector<models::SignalId> catalog(sim::demo_signals().size());
    for (std::size_t i = 0; i < catalog.size(); ++i) catalog[i] = static_cast<models::SignalId>(i);
    sim::DemoVehicle vehicle(catalog, seed);
    adapters::can::CandumpWriter writer(file.get());
    std::vector<models::Sample> samples;
    std::vector<adapters::can::CanFrame> frames;
    constexpr std::int64_t kChunk = 1'000'000'000;  // one second of data at a time
    for (std::int64_t until = 0; until < duration_ns;) {
        until = std::min(until + kChunk, duration_ns);
        samples.clear();
        frames.clear();
        vehicle.generate(until, samples);
        (*link)->encode(samples, frames);
        for (const auto& f : frames)
            if (!writer.write(f, interface)) {
                fmt::print(stderr, "fovea sim: writing '{}' failed: {}\n", *out_path,
                           std::strerror(errno));
                return kInputError;
            }
    }
    if (!writer.flush()) {
        fmt::print(stderr, "fovea sim: writing '{}' failed: {}\n", *out_path, std::strerror(errno));
        return kInputError;
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    fmt::print(stderr, "fovea sim: {:.1f} s of data, {} frames in {:.2f} s ({:.0f}x real time){}\n",
               static_cast<double>(duration_ns) * 1e-9, writer.frames_written(), wall,
               wall > 0 ? static_cast<double>(duration_ns) * 1e-9 / wall : 0.0,
               (*link)->clamped()
                   ? fmt::format(", {} values clamped to the DBC's range", (*link)->clamped())
                   : "");
    return kOk;
}

}  // namespace fovea::runtime::app
