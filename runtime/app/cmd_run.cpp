// fovea run --headless PROJECT ...: the whole pipeline without a window.

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "adapters/can/socketcan_source.h"
#include "adapters/sparkplug/broker_source.h"
#include "runtime/app/alarm_cli.h"
#include "runtime/app/cli.h"
#include "runtime/app/cli_values.h"
#include "runtime/app/commands.h"
#include "runtime/app/headless_run.h"
#include "runtime/app/run_outputs.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

namespace {

struct RunOptions {
    std::string project;
    bool headless = false;
    std::int64_t for_ns = 0;  // 0: until Ctrl-C (or the end of finite sources)
    std::optional<double> speed;
    std::int64_t timeout_ns = 0;
    OutputOptions outputs;
    std::string record;
};

// What each live CAN bus saw and recorded.
void print_can_summary(const runtime::Session& session) {
    for (const auto& source : session.sources()) {
        const auto* can = dynamic_cast<const adapters::can::SocketCanSource*>(source.get());
        if (!can) continue;
        const auto h = can->health();
        const auto st = can->stats();
        fmt::print(stderr,
                   "fovea: bus '{}': {} frames, {} error frames, bus state {}, kernel dropped {}, "
                   "link lost {} times, {} frames out of time order\n",
                   can->name(), can->status().frames, st.error_frames,
                   adapters::can::to_string(h.state), st.kernel_drops, st.link_losses,
                   st.frames_reordered);
        if (const auto rec = can->recorder_stats()) {
            fmt::print(stderr, "fovea: bus '{}': recorded {} frames in {} file(s){}{}\n",
                       can->name(), rec->frames, rec->files,
                       rec->lost_lines ? fmt::format(", {} lines LOST", rec->lost_lines) : "",
                       rec->last_error.empty() ? "" : ", " + rec->last_error);
            for (const auto& file : can->recorder_files())
                fmt::print(stderr, "fovea:   {}\n", file);
        }
    }
}

// What each Sparkplug broker delivered, and every problem it counted.
void print_sparkplug_summary(const runtime::Session& session) {
    for (const auto& source : session.sources()) {
        const auto* broker = dynamic_cast<const adapters::sparkplug::BrokerSource*>(source.get());
        if (!broker) continue;
        const auto s = broker->stats();
        fmt::print(stderr,
                   "fovea: sparkplug '{}': {} births, {} deaths, {} NDATA, {} samples ({} "
                   "historical, {} already seen), {} bad payloads, {} unknown aliases, {} wrong "
                   "datatypes, {} unknown metrics, {} messages of unknown nodes, {} seq gaps, {} "
                   "rebirth requests, {} nodes online\n",
                   broker->name(), s.births, s.deaths, s.data_messages, s.samples, s.historical,
                   s.duplicates, s.bad_payloads, s.unknown_aliases, s.wrong_datatypes,
                   s.unknown_metrics, s.unknown_nodes, s.seq_gaps, s.rebirth_requests,
                   s.nodes_online);
    }
}

models::Expected<runtime::SessionOptions, models::Diagnostic> session_options(const RunOptions& o) {
    runtime::SessionOptions options;
    options.sim_duration_ns = o.for_ns;
    options.sim_speed = o.speed;
    if (!o.record.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(o.record, ec);
        if (ec || !std::filesystem::is_directory(o.record))
            return models::unexpected(models::Diagnostic{
                .message = fmt::format("--record: cannot create the folder '{}': {}", o.record,
                                       ec ? ec.message() : "a file of that name exists")});
        options.record_dir = o.record;
    }
    return options;
}

int run(const RunOptions& o) {
    if (!o.headless)
        fmt::print(stderr, "fovea run: this build has no window yet; running headless\n");
    const auto options = session_options(o);
    if (!options) {
        print_error("fovea run", options.error());
        return kInputError;
    }
    const auto expected = read_expected(o.outputs);
    if (!expected) {
        print_error("fovea run", expected.error());
        return kInputError;
    }
    auto created = runtime::Session::open(o.project, *options);
    if (!created) {
        fmt::print(stderr, "{}", created.error().str());
        return kInputError;
    }
    runtime::Session& session = **created;
    const auto& buses = session.project().buses;
    if (options->record_dir && std::none_of(buses.begin(), buses.end(), [](const auto& b) {
            return b.kind == adapters::can::BusConfig::Kind::SocketCan && b.record;
        }))
        fmt::print(stderr, "fovea run: --record: '{}' has no live CAN bus to record\n", o.project);

    auto outputs = RunOutputs::attach(session, o.outputs, *expected);
    if (!outputs) {
        print_error("fovea run", outputs.error());
        return kInputError;
    }

    // A simulator at full speed ends by itself; wall time limits paced and live sources.
    const bool paced = session.live() || !(o.speed && *o.speed == 0.0);
    const RunOutcome outcome = run_session(
        session,
        {.wall_ns = paced ? o.for_ns : 0, .timeout_ns = o.timeout_ns, .interruptible = true});
    print_run_summary(session);
    print_can_summary(session);
    print_sparkplug_summary(session);
    print_alarm_summary(session);
    if (outcome.end != RunEnd::TimedOut)  // else the timeout's message names them
        print_silent_sources("fovea run", outcome);
    if (!outputs->finish("fovea run")) return kInputError;
    if (outcome.end == RunEnd::TimedOut) {
        print_timed_out("fovea run", outcome, o.timeout_ns);
        return kInputError;
    }
    return outputs->checked ? check_journal("fovea run", **expected, *outputs->checked) : kOk;
}

}  // namespace

Command declare_run(CLI::App& fovea) {
    auto* command = fovea.add_subcommand("run", "run the pipeline without a window");
    auto o = std::make_shared<RunOptions>();
    command->add_option("PROJECT", o->project, "the project file (.toml)")->required();
    command->add_flag("--headless", o->headless, "without a window (the only way this build runs)");
    command
        ->add_option("--for", o->for_ns,
                     "stop after this much data time; on a live project (SocketCAN, Modbus), "
                     "after this much wall time")
        ->type_name("DURATION")
        ->transform(duration_ns("10s, 500ms, 2min", false));
    command->add_option("--speed", o->speed, "scale simulated buses; max: as fast as possible")
        ->type_name("X|max")
        ->transform(speed_factor());
    command
        ->add_option("--timeout", o->timeout_ns,
                     "give up after this much wall time: exit code 1, naming the sources "
                     "still waiting")
        ->type_name("DURATION")
        ->transform(duration_ns("30s, 2min", false));
    declare_output_options(
        *command, o->outputs,
        {.samples = "write every ingested sample as CSV (time,signal,value,unit,quality), in "
                    "arrival order (a Sparkplug edge's historical data after the live rows it "
                    "came with; with a Sparkplug bus a sixth field, arrival, says late on "
                    "those); - for standard output",
         .expect_alarms = "compare the journal with one --alarms wrote before (a regression "
                          "check of a simulated run): print the lines that differ, exit code 3 "
                          "when any do"});
    command
        ->add_option("--record", o->record,
                     "append every frame of the live CAN buses to candump logs in DIR")
        ->type_name("DIR");
    command->footer(
        "On a live project the sources never finish: --for stops the run after that much wall "
        "time, and each source that delivered nothing by then is named on standard error. "
        "Without --for the run goes on until Ctrl-C (or --timeout).\n\n"
        "examples: fovea run --headless PROJECT --for 10s --samples out.csv --alarms alarms.csv\n"
        "          fovea run --headless PROJECT --speed max --for 240s --expect-alarms "
        "alarms.csv\n\n" +
        std::string(kExitCodes));
    return {command, [o] { return run(*o); }};
}

}  // namespace fovea::runtime::app
