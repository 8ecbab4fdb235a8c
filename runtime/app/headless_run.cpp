#include "runtime/app/headless_run.h"

#include <algorithm>
#include <cstdio>
#include <optional>

#include <fmt/format.h>

#include "adapters/modbus/modbus_source.h"
#include "runtime/app/interrupt_watch.h"
#include "runtime/duration.h"

namespace fovea::runtime::app {

namespace {

using clock = std::chrono::steady_clock;

clock::time_point after(clock::time_point start, std::int64_t ns) {
    return ns > 0 ? start + std::chrono::nanoseconds(ns) : clock::time_point::max();
}

std::vector<SourceAtEnd> sources_now(const Session& session) {
    std::vector<SourceAtEnd> out;
    for (const auto& source : session.sources()) {
        SourceAtEnd s;
        s.name = source->name();
        s.status = source->status();
        s.finished = source->finished();
        s.delivered = s.status.frames;
        // A Modbus line counts its requests as frames (a device that never answers is
        // still polled): what came in from it are the well-formed replies.
        if (const auto* modbus =
                dynamic_cast<const adapters::modbus::ModbusSource*>(source.get())) {
            s.delivered = modbus->stats().ok;
            s.unit = "replies";
        }
        out.push_back(std::move(s));
    }
    return out;
}

std::string last_error(const SourceAtEnd& s) {
    return s.status.last_error.empty() ? "" : "; last error: " + s.status.last_error;
}

}  // namespace

RunOutcome run_session(Session& session, const RunLimits& limits) {
    std::optional<InterruptWatch> interrupts;
    if (limits.interruptible) interrupts.emplace([&session] { session.wake(); });
    const auto interrupted = [&] { return interrupts && interrupts->interrupted(); };
    const auto reached = [&] { return limits.reached && limits.reached(); };

    const auto start = clock::now();
    const auto wall_end = after(start, limits.wall_ns);
    const auto timeout_end = after(start, limits.timeout_ns);
    auto next_report = limits.periodically ? start + limits.period : clock::time_point::max();
    session.start();
    RunOutcome outcome;
    for (;;) {
        session.wait_finished(std::min({wall_end, timeout_end, next_report}),
                              [&] { return interrupted() || reached(); });
        const auto now = clock::now();
        if (session.finished()) {
            outcome.end = RunEnd::Finished;
        } else if (interrupted()) {
            outcome.end = RunEnd::Interrupted;
        } else if (reached()) {
            outcome.end = RunEnd::Reached;
        } else if (now >= std::min(wall_end, timeout_end)) {
            // The earlier limit ended the run; at the same instant, it did what it was asked.
            outcome.end = wall_end <= timeout_end ? RunEnd::WallTime : RunEnd::TimedOut;
        } else {
            if (now >= next_report) {
                limits.periodically();
                next_report += limits.period;
            }
            continue;
        }
        break;
    }
    outcome.wall = clock::now() - start;
    outcome.sources = sources_now(session);
    session.stop();  // the engine takes everything delivered before it returns
    return outcome;
}

void print_run_summary(Session& session) {
    const auto stats = session.engine().stats();
    fmt::print(stderr,
               "fovea: {} samples in {} signals; queue dropped {}, out of order {}, unknown {}\n",
               stats.appended, session.registry().size(), stats.ingest.dropped, stats.out_of_order,
               stats.unknown_signal);
    for (const auto& source : session.sources()) {
        const auto s = source->status();
        fmt::print(stderr, "fovea: source '{}': {}, {} samples, {} dropped, {} errors{}{}\n",
                   source->name(), adapters::to_string(s.state), s.samples, s.dropped, s.errors,
                   s.last_error.empty() ? "" : ", last error: ", s.last_error);
    }
}

void print_silent_sources(std::string_view command, const RunOutcome& outcome) {
    const double seconds = std::chrono::duration<double>(outcome.wall).count();
    for (const auto& s : outcome.sources)
        if (s.delivered == 0)
            fmt::print(stderr, "{}: source '{}' delivered nothing in {:.1f} s ({}{})\n", command,
                       s.name, seconds, adapters::to_string(s.status.state), last_error(s));
}

void print_timed_out(std::string_view command, const RunOutcome& outcome, std::int64_t timeout_ns) {
    const std::string timeout = runtime::format_duration(timeout_ns);
    bool named = false;
    for (const auto& s : outcome.sources) {
        if (s.finished) continue;
        named = true;
        fmt::print(stderr, "{}: --timeout {} ran out, still waiting for source '{}' ({}, {}{})\n",
                   command, timeout, s.name, adapters::to_string(s.status.state),
                   s.delivered ? fmt::format("{} {} so far", s.delivered, s.unit)
                               : std::string("nothing delivered"),
                   last_error(s));
    }
    if (!named) fmt::print(stderr, "{}: --timeout {} ran out\n", command, timeout);
}

}  // namespace fovea::runtime::app
