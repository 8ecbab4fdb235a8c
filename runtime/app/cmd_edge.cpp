// fovea edge PROJECT --broker URL --group G --node N [--log LOG...]: the project's
// buses and devices (or a replay of logs) published as one Sparkplug B edge node
// (adapters/sparkplug/edge_publisher.h), headless.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "adapters/sparkplug/edge_publisher.h"
#include "runtime/app/cli.h"
#include "runtime/app/cli_values.h"
#include "runtime/app/commands.h"
#include "runtime/app/headless_run.h"
#include "runtime/app/replay_setup.h"
#include "runtime/app/run_outputs.h"
#include "runtime/edge_observer.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

namespace {

struct EdgeOptions {
    std::string project;
    adapters::sparkplug::EdgeConfig edge;
    std::vector<std::string> logs;
    std::optional<double> speed;  // 0: as fast as possible
    std::int64_t for_ns = 0;
    std::int64_t timeout_ns = 0;
    std::int64_t wait_ns = 30'000'000'000;
    std::int64_t drain_ns = 30'000'000'000;  // --drain-timeout
    OutputOptions outputs;                   // --alarms, --samples
};

void print_edge_summary(const adapters::sparkplug::EdgePublisher& edge,
                        const adapters::sparkplug::EdgeConfig& config) {
    const auto s = edge.stats();
    fmt::print(
        stderr,
        "fovea edge: node '{}/{}': {} births ({} asked for), {} NDATA with {} samples ({} "
        "historical), {} alarm events, {} connects, {} connection losses, bdSeq {}{}{}{}{}\n",
        config.group, config.node, s.births, s.rebirth_requests, s.data_messages, s.samples,
        s.historical, s.alarm_events, s.connects, s.connection_losses, s.bd_seq,
        s.backlog_dropped ? fmt::format(", {} samples LOST to a full backlog", s.backlog_dropped)
                          : "",
        s.bad_commands ? fmt::format(", {} bad commands", s.bad_commands) : "",
        s.host_offline ? fmt::format(", primary host offline {} times", s.host_offline) : "",
        s.last_error.empty() ? "" : "; last error: " + s.last_error);
    if (config.buffer_dir.empty()) return;
    const auto& b = s.buffer;
    fmt::print(stderr,
               "fovea edge: buffer {}: {} samples acknowledged by the broker; {} NDATA with {} "
               "samples stored, {} NDATA with {} samples sent from it, {} NDATA with {} samples "
               "waiting, {} NDATA with {} samples found at the start, {} torn records cut ({} "
               "bytes){}\n",
               config.buffer_dir.string(), s.acknowledged_samples, b.appended_messages,
               b.appended_samples, s.resent_messages, s.resent_samples, b.waiting_messages,
               b.waiting_samples, b.recovered_messages, b.recovered_samples, b.torn_records,
               b.torn_bytes,
               b.overflow_messages ? fmt::format(", {} NDATA with {} samples LOST to a full buffer",
                                                 b.overflow_messages, b.overflow_samples)
                                   : "");
}

// The line that says a stop gave up on the backlog: how much stays in the buffer, and why.
void print_left_in_buffer(const adapters::sparkplug::EdgePublisher& edge,
                          const adapters::sparkplug::EdgeConfig& config, std::int64_t waited_ns) {
    const auto s = edge.stats();
    if (config.buffer_dir.empty() || s.buffer.waiting_messages == 0) return;
    fmt::print(stderr,
               "fovea edge: gave up after waiting {} s for the broker {} to take the backlog: {} "
               "NDATA with {} samples stay in the buffer {}; the next start with this --buffer "
               "sends them{}\n",
               static_cast<double>(waited_ns) / 1e9, config.connection.broker,
               s.buffer.waiting_messages, s.buffer.waiting_samples, config.buffer_dir.string(),
               s.last_error.empty() ? "" : " (last error: " + s.last_error + ")");
}

// The session: the project's own sources, or the logs replayed through its buses.
models::Expected<std::unique_ptr<runtime::Session>, std::string> make_session(
    const EdgeOptions& o) {
    if (o.logs.empty()) {
        auto opened =
            runtime::Session::open(o.project, {.sim_speed = o.speed, .sim_duration_ns = o.for_ns});
        if (!opened) return models::unexpected(opened.error().str());
        return std::move(*opened);
    }
    const auto sorted = sort_logs({o.logs.begin(), o.logs.end()});
    if (!sorted) return models::unexpected(sorted.error().str() + "\n");
    auto opened = runtime::Session::open(o.project, {.sources_from_logs = true});
    if (!opened) return models::unexpected(opened.error().str());
    const double speed = o.speed.value_or(1.0);
    auto made =
        make_replay(std::move(*opened), *sorted,
                    speed > 0 ? std::make_shared<adapters::replay::ReplayPacer>(speed) : nullptr);
    if (!made) return models::unexpected(made.error().str());
    fmt::print(stderr, "{}", made->warnings.str());
    return std::move(made->session);
}

int edge(const CLI::App& command, const EdgeOptions& o) {
    if (!adapters::sparkplug::valid_keepalive(o.edge.connection.keepalive_ns))
        return usage_error(command,
                           "--keepalive is whole seconds from 5s to 65535s (MQTT, libmosquitto)");
    if (auto address = adapters::sparkplug::parse_broker_url(o.edge.connection.broker); !address)
        return usage_error(command, "--broker: " + address.error());
    if (!o.edge.connection.password_file.empty() && o.edge.connection.username.empty())
        return usage_error(command, "--password-file needs --username");
    auto made = make_session(o);
    if (!made) {
        fmt::print(stderr, "{}", made.error());
        return kInputError;
    }
    runtime::Session& session = **made;
    auto publisher = adapters::sparkplug::EdgePublisher::create(o.edge, session.registry());
    if (!publisher) {
        return usage_error(command, publisher.error());
    }
    adapters::sparkplug::EdgePublisher& edge = **publisher;
    runtime::EdgeObserver observer(edge, session.alarms().rules(), session.registry());
    session.engine().add_observer(observer);
    session.alarms().add_listener(observer);
    auto outputs = RunOutputs::attach(session, o.outputs, std::nullopt);
    if (!outputs) {
        print_error("fovea edge", outputs.error());
        return kInputError;
    }
    if (auto started = edge.start(); !started) {
        fmt::print(stderr, "fovea edge: {}\n", started.error());
        return kInputError;
    }
    // The first birth before the first sample, so a replay at full speed is live data
    // and not one long backlog; an unreachable broker is retried meanwhile.
    if (!edge.wait_born(o.wait_ns))
        fmt::print(stderr,
                   "fovea edge: no birth within {} s (broker {} unreachable{}); samples wait in "
                   "the backlog\n",
                   static_cast<double>(o.wait_ns) / 1e9, o.edge.connection.broker,
                   o.edge.primary_host.empty()
                       ? ""
                       : ", or primary host '" + o.edge.primary_host + "' offline");
    const bool paced = session.live() || !(o.speed && *o.speed == 0.0);
    const RunOutcome outcome = run_session(
        session,
        {.wall_ns = paced ? o.for_ns : 0, .timeout_ns = o.timeout_ns, .interruptible = true});
    // A replay that ended waits up to --drain-timeout for the broker (and the primary host)
    // and sends what its buffer holds before the NDEATH; what is left then stays on disk for
    // the next start, as after an interrupt (which waits 5 s).
    const std::int64_t drain_ns = outcome.end == RunEnd::Finished ? o.drain_ns : 5'000'000'000;
    edge.stop(drain_ns);
    print_run_summary(session);
    print_edge_summary(edge, o.edge);
    print_left_in_buffer(edge, o.edge, drain_ns);
    if (!outputs->finish("fovea edge")) return kInputError;
    if (outcome.end == RunEnd::TimedOut) {
        print_timed_out("fovea edge", outcome, o.timeout_ns);
        return kInputError;
    }
    return kOk;
}

// How to reach the broker, beyond its URL: the options a connection has.
void add_connection_options(CLI::App& command, adapters::sparkplug::ConnectionConfig& c) {
    command.add_option("--username", c.username, "the broker's user name")->type_name("USER");
    command
        .add_option("--password-file", c.password_file, "a file whose first line is the password")
        ->check(CLI::ExistingFile.description(""))
        ->type_name("FILE");
    command
        .add_option("--ca-file", c.ca_file,
                    "TLS (mqtts://): the CA the broker's certificate must chain to")
        ->check(CLI::ExistingFile.description(""))
        ->type_name("FILE");
    command
        .add_option("--keepalive", c.keepalive_ns,
                    "MQTT keepalive (whole seconds, at least 5s); the broker declares the "
                    "node dead after 1.5 times this")
        ->type_name("DURATION")
        ->default_str("10s")
        ->transform(duration_ns("5s, 1min", false));
}

}  // namespace

Command declare_edge(CLI::App& fovea) {
    auto* command = fovea.add_subcommand(
        "edge", "publish the project's signals as a Sparkplug B edge node through an MQTT broker");
    auto o = std::make_shared<EdgeOptions>();
    auto& c = o->edge.connection;
    command->add_option("PROJECT", o->project, "the project file (.toml)")->required();
    command->add_option("--broker", c.broker, "the broker: mqtt://HOST:PORT, or mqtts://HOST:PORT")
        ->required()
        ->type_name("URL");
    command->add_option("--group", o->edge.group, "the Sparkplug group id")
        ->required()
        ->type_name("GROUP");
    command->add_option("--node", o->edge.node, "this edge node's id")
        ->required()
        ->type_name("NODE");
    repeatable(
        command->add_option("--log", o->logs,
                            "replay this log (as fovea replay does) instead of the project's own "
                            "buses; give --log several times for more"))
        ->type_name("LOG");
    command
        ->add_option("--speed", o->speed,
                     "replay or simulation speed (default 1; max: as fast as the broker takes it)")
        ->type_name("X|max")
        ->transform(speed_factor());
    add_connection_options(*command, c);
    command
        ->add_option("--primary-host", o->edge.primary_host,
                     "publish only while this host application's STATE is online (Sparkplug "
                     "5.2); samples wait meanwhile")
        ->type_name("HOST_ID");
    command
        ->add_option("--batch", o->edge.batch_ns,
                     "the longest a sample waits for its NDATA message")
        ->type_name("DURATION")
        ->default_str("10ms")
        ->transform(duration_ns("10ms, 100ms", false));
    command
        ->add_option("--backlog", o->edge.backlog_limit,
                     "samples kept while the broker or the primary host is away (the oldest "
                     "beyond are lost, and counted)")
        ->type_name("N")
        ->default_str("10000000");
    command
        ->add_option("--buffer", o->edge.buffer_dir,
                     "store and forward: while the broker is away, NDATA goes to files in this "
                     "folder (kept across restarts) and is sent as historical data after the "
                     "next birth; NDATA at QoS 1, delivered when acknowledged")
        ->type_name("DIR");
    command
        ->add_option("--buffer-size", o->edge.buffer_bytes,
                     "the most the buffer holds on disk; when full, its oldest eighth is "
                     "dropped (and counted)")
        ->type_name("SIZE")
        ->default_str("1GB")
        ->transform(byte_size(64000, "must be a size of at least 64kB (1GB, 512MiB, 64000)"));
    command
        ->add_option("--resend-rate", o->edge.resend_rate,
                     "NDATA messages a second sent from the buffer, beside the live data")
        ->type_name("N")
        ->default_str("200")
        ->transform(real_number(0, 1e6, true, "must be a number of messages a second above 0"));
    command
        ->add_option("--drain-timeout", o->drain_ns,
                     "when a replay or --for run ends: wait at most this long for the broker "
                     "(and the primary host) to take what is not yet sent and, with --buffer, "
                     "the buffer's backlog; what is left then stays in the --buffer folder")
        ->type_name("DURATION")
        ->default_str("30s")
        ->transform(duration_ns("30s, 5min", true));
    command
        ->add_option("--for", o->for_ns,
                     "stop after this much data time (simulation) or wall time (live, paced)")
        ->type_name("DURATION")
        ->transform(duration_ns("10s, 2min", false));
    command
        ->add_option("--wait", o->wait_ns,
                     "wait this long for the first birth before the data starts")
        ->type_name("DURATION")
        ->default_str("30s")
        ->transform(duration_ns("10s, 2min", false));
    command
        ->add_option("--timeout", o->timeout_ns, "give up after this much wall time (exit code 1)")
        ->type_name("DURATION")
        ->transform(duration_ns("30s, 2min", false));
    declare_output_options(*command, o->outputs, {.samples = "also write every sample here"});
    command->footer(
        "Topics: spBv1.0/GROUP/NBIRTH|NDATA|NDEATH/NODE (NDEATH is the will), commands on "
        "spBv1.0/GROUP/NCMD/NODE (Node Control/Rebirth), the alarm journal's rows on "
        "fovea/alarms/GROUP/NODE, the edge's own events (a buffer overflow) on "
        "fovea/status/GROUP/NODE. A replay ends with an NDEATH, after what its --buffer "
        "holds (within --drain-timeout). See docs/deployment.md.\n\n"
        "examples: fovea edge line1.toml --broker mqtt://broker:1883 --group plant --node line1\n"
        "          fovea edge car.toml --broker mqtts://broker:8883 --ca-file ca.crt --username "
        "car7 --password-file car7.pw --group fleet --node car7 --log drive.log --speed max\n\n" +
        std::string(kExitCodes));
    return {command, [command, o] { return edge(*command, *o); }};
}

}  // namespace fovea::runtime::app
