// fovea replay PROJECT --log LOG...: a recorded session through the same engine and
// alarm engine as a live one. Data time comes from the log, so the journal is the same
// at any speed and on every replay.

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "adapters/can/log_source.h"
#include "runtime/app/alarm_cli.h"
#include "runtime/app/cli.h"
#include "runtime/app/cli_values.h"
#include "runtime/app/commands.h"
#include "runtime/app/dbc_options.h"
#include "runtime/app/gui/replay_window.h"
#include "runtime/app/gui/window_app.h"
#include "runtime/app/headless_run.h"
#include "runtime/app/replay_checkpoints.h"
#include "runtime/app/replay_setup.h"
#include "runtime/app/run_outputs.h"
#include "runtime/app/terminal_progress.h"
#include "runtime/checkpoint.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

namespace {

struct ReplayOptions {
    std::string project;
    DbcOptions dbc;                 // instead of the project: one made in memory (dbc_options.h)
    std::vector<std::string> logs;  // --log
    std::vector<std::string> more_logs;  // the arguments after PROJECT
    std::vector<std::string> buses;      // --bus LOGBUS=PROJECTBUS
    bool headless = false;
    std::optional<double> speed;  // 0: as fast as possible
    std::int64_t timeout_ns = 0;
    // --from, --to: the span whose rows the outputs write, after the logs' first frame.
    std::optional<std::int64_t> from_ns, to_ns;
    OutputOptions outputs;
    bool ranged() const { return from_ns || to_ns; }
};

// Events are stamped with the time they were due, but staleness is only checked at the
// engine's ticks: everything stamped up to --to is known once data time is one tick past.
const std::int64_t kFoundWithinNs = runtime::EngineConfig{}.tick_ns;

// The pace of a headless replay (null: as fast as the engine takes the samples). With
// --from, what comes before it goes out at once: it only builds up the state (the model's
// history, alarm states and timers, DOI) that the rows from --from on depend on. With
// --to, the replay pauses one tick past it. `start`: the logs' first data time when it is
// known before the replay (a replay from a kept checkpoint, whose first sample is later).
std::shared_ptr<adapters::replay::ReplayPacer> headless_pacer(const ReplayOptions& o,
                                                              std::optional<std::int64_t> start) {
    const double speed = o.speed.value_or(1.0);
    if (speed == 0 && !o.ranged()) return nullptr;
    auto pacer = std::make_shared<adapters::replay::ReplayPacer>(speed);
    if (o.from_ns && start) pacer->fast_forward_to(*start + *o.from_ns);
    if (o.from_ns && !start) pacer->fast_forward_to_offset(*o.from_ns);
    if (o.to_ns && start) pacer->pause_at(*start + *o.to_ns + kFoundWithinNs);
    if (o.to_ns && !start) pacer->pause_at_offset(*o.to_ns + kFoundWithinNs);
    return pacer;
}

// --from/--to: whether a row at data time t_ns is in the range (the logs' first frame is
// known before any sample reaches the engine, so before any row).
JournalFile::KeepTime in_range(const ReplayOptions& o,
                               std::shared_ptr<adapters::replay::ReplayPacer> pacer,
                               std::optional<std::int64_t> known_start) {
    if (!o.ranged()) return {};
    return [pacer = std::move(pacer), from = o.from_ns.value_or(0),
            to = o.to_ns.value_or(std::numeric_limits<std::int64_t>::max()),
            start = known_start](std::int64_t t_ns) mutable {
        if (!start) start = pacer->start();
        if (!start) return false;
        const std::int64_t offset = t_ns - *start;
        return offset >= from && offset <= to;
    };
}

// --from on CAN logs: the latest kept checkpoint before it (`fovea index --project`, the
// replay window), restored into the replay's session, whose logs then resume from their
// index; a file that cannot be used is said on stderr, and the replay plays from the start.
std::optional<KeptStart> kept_start_for(const ReplayOptions& o, runtime::Session& fresh,
                                        const ReplayLogs& logs) {
    if (!o.from_ns || logs.can_logs.empty()) return std::nullopt;
    KeptLookup lookup = kept_start(fresh, logs, *o.from_ns);
    if (!lookup.refused.empty())
        fmt::print(stderr,
                   "fovea replay: {}; playing the logs from the start (`fovea index --project` "
                   "keeps new checkpoints)\n",
                   lookup.refused);
    if (lookup.start)
        fmt::print(
            stderr, "fovea replay: from the kept checkpoint at {:.3f} s ({})\n",
            static_cast<double>(lookup.start->checkpoint.t_ns - lookup.start->start_ns) / 1e9,
            lookup.start->file.string());
    return std::move(lookup.start);
}

// On a terminal, how far the replay has read through its CAN logs (terminal_progress.h);
// a sample log's replay shows none.
std::unique_ptr<TerminalProgress> replay_progress(const ReplayLogs& logs) {
    if (logs.can_logs.empty()) return nullptr;
    std::uint64_t total = 0;
    for (const auto& log : logs.can_logs) {
        std::error_code no_size;
        const std::uint64_t size = std::filesystem::file_size(log, no_size);
        if (!no_size) total += size;
    }
    std::string label = "fovea replay " + logs.can_logs.front().string();
    if (logs.can_logs.size() > 1) label += fmt::format(" (+{} logs)", logs.can_logs.size() - 1);
    return std::make_unique<TerminalProgress>(std::move(label), total);
}

int replay_headless(const ReplayOptions& o, std::unique_ptr<runtime::Session> opened,
                    const ReplayLogs& sorted, const std::optional<ExpectedJournal>& expected) {
    const std::optional<KeptStart> kept = kept_start_for(o, *opened, sorted);
    ReplayLogs logs = sorted;
    if (kept) logs.resume = kept->resume;
    const std::optional<std::int64_t> known_start =
        kept ? std::optional(kept->start_ns) : std::nullopt;
    const auto pacer = headless_pacer(o, known_start);
    auto made = make_replay(std::move(opened), logs, pacer);
    if (!made) {
        fmt::print(stderr, "{}", made.error().str());
        return kInputError;
    }
    Replay& replay = *made;
    fmt::print(stderr, "{}", replay.warnings.str());
    runtime::Session& session = *replay.session;
    if (kept) runtime::restore_checkpoint(session, kept->checkpoint);
    auto outputs =
        RunOutputs::attach(session, o.outputs, expected, in_range(o, pacer, known_start));
    if (!outputs) {
        print_error("fovea replay", outputs.error());
        return kInputError;
    }

    RunLimits limits{.timeout_ns = o.timeout_ns, .interruptible = true};
    if (o.to_ns) {
        pacer->on_pause([&session] { session.wake(); });
        limits.reached = [&pacer] { return pacer->paused(); };
    }
    const auto progress = replay.can ? replay_progress(logs) : nullptr;
    if (progress) {
        limits.periodically = [&] { progress->update(replay.can->stats().bytes_read); };
        limits.period = std::chrono::milliseconds(100);
    }
    const RunOutcome outcome = run_session(session, limits);
    if (progress) progress->finish();  // before the summary lines
    if (outcome.end == RunEnd::Reached) {
        // Paused past --to with every sample up to there delivered: the engine's data time
        // is taken there too, wherever the last sample was (a gap in the log), as the
        // next sample would have taken it in the full replay. The engine thread has
        // stopped, so this thread steps the engine.
        session.engine().step(known_start.value_or(pacer->start().value_or(0)) + *o.to_ns +
                              kFoundWithinNs);
    } else if (o.to_ns && outcome.end == RunEnd::Finished) {
        fmt::print(stderr, "fovea replay: the logs end before --to\n");
    }
    bool ok = true;
    fmt::print(stderr, "{}", replay_summary(replay, ok));
    print_alarm_summary(session);
    if (!outputs->finish("fovea replay")) ok = false;
    if (!outputs->write_report(session, replay_counts(replay, logs), "fovea replay")) ok = false;
    if (outcome.end == RunEnd::TimedOut) {
        print_timed_out("fovea replay", outcome, o.timeout_ns);
        ok = false;
    }
    if (!ok) return kInputError;
    return outputs->checked ? check_journal("fovea replay", *expected, *outputs->checked) : kOk;
}

int replay(const CLI::App& command, const ReplayOptions& o, char** argv) {
    std::vector<std::filesystem::path> logs(o.logs.begin(), o.logs.end());
    // With --dbc there is no PROJECT, nor with a sample log first: the first argument is
    // a log.
    const bool first_is_log =
        o.dbc.given() || std::filesystem::path(o.project).extension() == ".csv";
    const std::string project_file = first_is_log ? "" : o.project;
    if (first_is_log && !o.project.empty()) logs.emplace_back(o.project);
    logs.insert(logs.end(), o.more_logs.begin(), o.more_logs.end());
    if (!o.dbc.given() && project_file.empty() && !sample_logs_only(logs))
        return usage_error(command, project_or_dbc(project_file, o.dbc, logs));
    if (logs.empty()) return usage_error(command, "no log given (--log LOG)");
    if (o.ranged() && !(o.headless || o.outputs.any()))
        return usage_error(command, "--from and --to need --headless");
    if (o.ranged() && !o.outputs.report.empty())
        return usage_error(command, "--report covers a whole replay: not with --from or --to");
    if (o.from_ns && o.to_ns && *o.to_ns < *o.from_ns)
        return usage_error(command, "--to is before --from");
    const auto sorted = sort_logs(logs, o.buses);
    if (!sorted) return usage_error(command, sorted.error().message);
    const bool headless = o.headless || o.outputs.any();
    if (!headless && !gui::display_available()) {
        fmt::print(stderr, "fovea replay: no display (set DISPLAY or use --headless)\n");
        return kUsageError;
    }
    // The logs are the sources: the project's buses and devices only define signals.
    auto opened = open_session(project_file, o.dbc, logs, {.sources_from_logs = true});
    if (!opened) {
        fmt::print(stderr, "{}", opened.error().str());
        return kInputError;
    }
    const auto expected = read_expected(o.outputs);
    if (!expected) {
        print_error("fovea replay", expected.error());
        return kInputError;
    }
    if (headless) return replay_headless(o, std::move(*opened), *sorted, *expected);
    // The window builds a session of its own for every seek back.
    runtime::Project project = (*opened)->project();
    opened->reset();
    int qt_argc = 1;
    return gui::open_replay_window(std::move(project), *sorted, o.speed.value_or(1.0), qt_argc,
                                   argv);
}

}  // namespace

Command declare_replay(CLI::App& fovea, char** argv) {
    auto* command =
        fovea.add_subcommand("replay", "replay a recorded session (alarm journal with --alarms)");
    auto o = std::make_shared<ReplayOptions>();
    command->add_option("PROJECT", o->project,
                        "the project file (.toml), unless --dbc or the logs are sample logs");
    declare_dbc_options(*command, o->dbc, false);
    command->add_option("LOG", o->more_logs, "more logs, as with --log");
    repeatable(
        command->add_option(
            "--log", o->logs,
            "a CAN log (candump, Vector ASC or BLF, PEAK TRC or ASAM MDF4, told by its content; "
            "e.g. from `fovea sim` or `candump -l`), "
            "decoded with each bus's DBC, or a sample log that `fovea run --samples` "
            "wrote (.csv); give --log several times for more"))
        ->type_name("LOG");
    repeatable(command->add_option("--bus", o->buses,
                                   "the logs' bus LOGBUS (a candump interface or a channel "
                                   "number) is the project's bus PROJECTBUS; repeat for more"))
        ->type_name("LOGBUS=PROJECTBUS");
    command->add_flag("--headless", o->headless, "without the window");
    command
        ->add_option("--speed", o->speed,
                     "data seconds per wall second (default 1; max: as fast as possible)")
        ->type_name("X|max")
        ->transform(speed_factor());
    command
        ->add_option("--timeout", o->timeout_ns,
                     "headless: give up after this much wall time (exit code 1, naming the "
                     "sources still waiting)")
        ->type_name("DURATION")
        ->transform(duration_ns("30s, 2min", false));
    command
        ->add_option("--from", o->from_ns,
                     "headless: write the rows (--alarms, --expect-alarms, --samples) from this "
                     "data time on, in seconds after the logs' first frame; the replay plays "
                     "the logs at once up to here, from their start or from a kept checkpoint "
                     "(`fovea index --project`), so the alarm states and timers are those of "
                     "the full replay")
        ->type_name("DURATION")
        ->transform(duration_ns("90s, 1.5min", true));
    command
        ->add_option("--to", o->to_ns,
                     "headless: write the rows up to and including this data time (after the "
                     "logs' first frame), then stop")
        ->type_name("DURATION")
        ->transform(duration_ns("150s", true));
    declare_output_options(
        *command, o->outputs,
        {.samples = "write every replayed sample as CSV",
         .expect_alarms = "compare the journal with one that --alarms wrote before (a regression "
                          "check): print the lines that differ, exit code 3 when any do",
         .report = true});
    command->footer(
        "Without --headless (and without --alarms, --expect-alarms, --samples or --report) the "
        "replay opens in the window, with a timeline to play, pause, seek, change speed and jump "
        "from alarm to alarm; View > Explore opens the explore panel on the logs (its brush's "
        "focused intervals shown on the timeline, Ctrl+Shift+Right/Left jumping between them, "
        "the brushed signals' instruments raised on the board while the cursor is in one).\n\n"
        "examples: fovea replay PROJECT --log drive.log --speed 10\n"
        "          fovea replay PROJECT --log drive.log --headless --speed max --alarms "
        "alarms.csv\n"
        "          fovea replay PROJECT --log drive.log --speed max --expect-alarms "
        "alarms.csv\n"
        "          fovea replay PROJECT --log drive.log --speed max --report report.html\n"
        "          fovea replay PROJECT --log drive.log --headless --speed max --from 90s --to "
        "150s --alarms alarms.csv\n"
        "          fovea replay --dbc car.dbc --log drive.log\n"
        "          fovea replay --log samples.csv\n\n"
        "With --dbc instead of a PROJECT the replay runs the project `fovea new` would write "
        "for the DBCs and logs, made in memory (File > Save project as... keeps it). Sample "
        "logs (.csv) need no PROJECT: their signals are the ones they name, with the units "
        "they give, on a generated board (one group per signal-name prefix). A PROJECT "
        "without [[group]] replays on its generated board too.\n\n"
        "--from T1 --to T2 write the rows a full replay writes with times in [T1, T2], byte for "
        "byte: the logs play at once up to T1, then at --speed. They play from the latest "
        "checkpoint before T1 that `fovea index --project PROJECT LOG` or the replay window "
        "kept (it says so on standard error), else from their start.\n\n"
        "On a terminal, a headless replay of CAN logs shows a progress line on standard error "
        "(the percent of the logs read, MB/s, time left); none when standard error is not a "
        "terminal. The window shows its scan of the logs and its index building in the status "
        "bar.\n\n" +
        std::string(kExitCodes));
    return {command, [command, o, argv] { return replay(*command, *o, argv); }};
}

}  // namespace fovea::runtime::app
