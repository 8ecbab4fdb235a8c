#pragma once
// How a headless command runs a session and how the run ends (issue #26: a headless
// command never waits forever on live sources). The sources run until they finish, a
// wall-time limit (--for on paced sources, --at on a live project), a condition the
// command gives (a replay reached its --at), Ctrl-C, or --timeout; then the session is
// stopped, and what each source had delivered is kept for the report.
// Thread contract: the command's thread only.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "adapters/source.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

struct RunLimits {
    std::int64_t wall_ns = 0;     // stop after this much wall time (0: none)
    std::int64_t timeout_ns = 0;  // --timeout: give up after this much wall time (0: none)
    bool interruptible = false;   // Ctrl-C and SIGTERM stop the run
    // Stop once this holds; checked whenever the session is woken (Session::wake()).
    std::function<bool()> reached;
    // Called every `period` of wall time while the run waits: the console demo's board
    // (each second), a batch replay's progress line.
    std::function<void()> periodically;
    std::chrono::milliseconds period{1000};
};

enum class RunEnd { Finished, Reached, WallTime, Interrupted, TimedOut };

// A source as the run left it, taken before the session stopped it.
struct SourceAtEnd {
    std::string name;
    adapters::SourceStatus status;
    std::uint64_t delivered = 0;       // what came in: frames (log lines), or replies
    std::string_view unit = "frames";  // of `delivered`
    bool finished = false;
};

struct RunOutcome {
    RunEnd end = RunEnd::Finished;
    std::chrono::nanoseconds wall{0};  // from start() to the end
    std::vector<SourceAtEnd> sources;
};

// Starts `session` (observers must be attached), waits as `limits` say, stops it.
RunOutcome run_session(Session& session, const RunLimits& limits);

// After the session stopped: what the engine took ("fovea: N samples in M signals; queue
// dropped ...") and one line per source (state, samples, drops, errors).
void print_run_summary(Session& session);

// "fovea render: source 'plc' delivered nothing in 2.0 s (down; last error: ...)", one
// line per source that delivered nothing.
void print_silent_sources(std::string_view command, const RunOutcome& outcome);
// After RunEnd::TimedOut: that --timeout ran out, and which sources were still waiting
// (every source that had not finished), one line each.
void print_timed_out(std::string_view command, const RunOutcome& outcome, std::int64_t timeout_ns);

}  // namespace fovea::runtime::app
