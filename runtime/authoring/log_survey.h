#pragma once
// What CAN logs say about a database before a project is written for it: which
// messages occur, how often, on which interface, and what values each signal took.
// `fovea new --log` keeps only the messages that occur, takes ranges where the DBC has
// none and periods where it gives no cycle time (dbc_project.h).
// Thread contract: one thread (the decoder's scratch space).

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "adapters/can/decoder.h"
#include "models/diagnostic.h"
#include "models/expected.h"

namespace fovea::runtime::authoring {

struct MessageSurvey {
    std::uint64_t frames = 0;
    // The typical gap between two frames (the median), when the frames come regularly:
    // at least kMinFramesForPeriod of them, nine gaps in ten at most twice the median and
    // none longer than kMaxGapInPeriods medians, nor since the message's last frame to
    // the logs' last. 0: too few frames, sent on events, in bursts, or stopped.
    std::int64_t period_ns = 0;
};

struct SignalSurvey {
    std::uint64_t values = 0;  // decoded values that were numbers
    double min = 0.0, max = 0.0;
};

struct LogSurvey {
    std::vector<MessageSurvey> messages;  // by Decoder::message() index
    std::vector<SignalSurvey> signals;    // by Decoder::signal() index
    std::uint64_t frames = 0;             // frames read from every log
    std::uint64_t matched = 0;            // frames some message of the decoder took
    // Frames matched per interface name (candump interface, ASC channel).
    std::map<std::string, std::uint64_t> matched_on;
    std::vector<std::string> interfaces;  // every interface the logs name, first seen first
    // The first kUnmatchedKept identifiers no message takes (id, extended), for messages.
    std::vector<std::pair<std::uint32_t, bool>> unmatched;
};

inline constexpr std::size_t kUnmatchedKept = 6;

inline constexpr std::uint64_t kMinFramesForPeriod = 5;
// The default [project] stale_factor: a longer gap would have made the stale alarm of
// that period fire during the log.
inline constexpr std::int64_t kMaxGapInPeriods = 3;

// Reads every frame of `logs` through `decoder`. Errors: a log that cannot be opened or
// read. A log's malformed lines are warnings in `warnings` (with their positions).
models::Expected<LogSurvey, models::Diagnostics> survey_logs(
    adapters::can::Decoder& decoder, std::span<const std::filesystem::path> logs,
    models::Diagnostics& warnings);

}  // namespace fovea::runtime::authoring
