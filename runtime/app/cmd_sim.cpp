// fovea sim: the demo vehicle's scenario as a candump log, far faster than real time.

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "adapters/can/candump.h"
#include "adapters/sim/demo_can.h"
#include "adapters/sim/demo_vehicle.h"
#include "runtime/app/cli.h"
#include "runtime/app/cli_values.h"
#include "runtime/app/commands.h"

namespace fovea::runtime::app {

namespace sim = adapters::sim;

namespace {

struct SimOptions {
    std::int64_t duration_ns = static_cast<std::int64_t>(sim::kCycleSeconds * 1e9);
    std::uint64_t seed = 1;
    std::string dbc;
    std::string interface = "vcan0";
    std::string out;
};

struct FileCloser {
    void operator()(std::FILE* f) const {
        if (f && f != stdout) std::fclose(f);
    }
};

int write_scenario(const SimOptions& o) {
    models::Diagnostics diagnostics;
    auto db = sim::load_sim_dbc(o.dbc, diagnostics);
    fmt::print(stderr, "{}", diagnostics.str());
    if (!db || diagnostics.has_errors()) return kInputError;
    auto link = sim::DemoCanLink::create(std::move(*db));
    if (!link) {
        fmt::print(stderr, "{}\n", link.error().str());
        return kInputError;
    }
    std::unique_ptr<std::FILE, FileCloser> file(o.out == "-" ? stdout
                                                             : std::fopen(o.out.c_str(), "wb"));
    if (!file) {
        fmt::print(stderr, "fovea sim: cannot write '{}': {}\n", o.out, std::strerror(errno));
        return kInputError;
    }
    const auto wall_start = std::chrono::steady_clock::now();
    std::vector<models::SignalId> catalog(sim::demo_signals().size());
    for (std::size_t i = 0; i < catalog.size(); ++i) catalog[i] = static_cast<models::SignalId>(i);
    sim::DemoVehicle vehicle(catalog, o.seed);
    adapters::can::CandumpWriter writer(file.get());
    std::vector<models::Sample> samples;
    std::vector<adapters::can::CanFrame> frames;
    constexpr std::int64_t kChunk = 1'000'000'000;  // one second of data at a time
    for (std::int64_t until = 0; until < o.duration_ns;) {
        until = std::min(until + kChunk, o.duration_ns);
        samples.clear();
        frames.clear();
        vehicle.generate(until, samples);
        (*link)->encode(samples, frames);
        for (const auto& f : frames)
            if (!writer.write(f, o.interface)) {
                fmt::print(stderr, "fovea sim: writing '{}' failed: {}\n", o.out,
                           std::strerror(errno));
                return kInputError;
            }
    }
    if (!writer.flush()) {
        fmt::print(stderr, "fovea sim: writing '{}' failed: {}\n", o.out, std::strerror(errno));
        return kInputError;
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    fmt::print(stderr, "fovea sim: {:.1f} s of data, {} frames in {:.2f} s ({:.0f}x real time){}\n",
               static_cast<double>(o.duration_ns) * 1e-9, writer.frames_written(), wall,
               wall > 0 ? static_cast<double>(o.duration_ns) * 1e-9 / wall : 0.0,
               (*link)->clamped()
                   ? fmt::format(", {} values clamped to the DBC's range", (*link)->clamped())
                   : "");
    return kOk;
}

}  // namespace

Command declare_sim(CLI::App& fovea) {
    auto* command = fovea.add_subcommand("sim", "write the demo scenario as a candump log");
    auto o = std::make_shared<SimOptions>();
    command->add_option("--out", o->out, "the log to write; - for standard output")
        ->type_name("FILE")
        ->required();
    command->add_option("--for", o->duration_ns, "how much data time to write")
        ->type_name("DURATION")
        ->default_str(fmt::format("{}s", sim::kCycleSeconds))
        ->transform(duration_ns("180s, 10min", false));
    command->add_option("--seed", o->seed, "the scenario's random seed")
        ->type_name("N")
        ->default_str("1")
        ->transform(whole_number(0, UINT64_MAX, "\"{}\" is not a whole number"));
    command->add_option("--dbc", o->dbc, "encode with this DBC instead of the bundled demo.dbc")
        ->type_name("FILE");
    command->add_option("--interface", o->interface, "the interface name written in the log")
        ->type_name("NAME")
        ->default_str("vcan0");
    command->footer(
        "Writes the demo vehicle's scenario (models/demo/demo.toml's bus) as the CAN frames of "
        "the demo DBC, in candump -l form that canplayer replays and `fovea decode` reads. "
        "Times start at 0.\n\n"
        "example: fovea sim --for 240s --out demo.log\n\n" +
        std::string(kExitCodes));
    return {command, [o] { return write_scenario(*o); }};
}

}  // namespace fovea::runtime::app
