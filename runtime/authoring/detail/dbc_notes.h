#pragma once
// The words of a project generated from DBC files (dbc_project.h): the comments above
// its tables, its alarm messages, and its located errors. Private to dbc_project.cpp.

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "adapters/can/dbc.h"
#include "adapters/can/decoder.h"
#include "models/diagnostic.h"
#include "runtime/authoring/board_placement.h"
#include "runtime/authoring/dbc_project.h"
#include "runtime/authoring/log_survey.h"

namespace fovea::runtime::authoring::detail {

// One message that becomes a group, and what of it is left off the instruments.
struct MessagePlan {
    std::uint32_t message = 0;             // Decoder::message() index
    std::string node;                      // the sending node; empty: none named
    std::vector<std::uint32_t> shown;      // Decoder::signal() indices
    std::vector<std::string> bookkeeping;  // counters and checksums
    std::vector<std::string> switches;     // multiplexor switches
};

// What the logs showed of one signal.
struct Observation {
    double min = 0.0, max = 0.0;
    std::int64_t period_ns = 0;  // 0: not taken from the logs
};

// "drive.log" or "a.log, b.log".
std::string log_names(const std::vector<std::filesystem::path>& logs);
// The scale range for values seen between min and max: that range, or for a constant
// one from 0 to the value (0 .. 1 for a constant 0).
std::pair<double, double> observed_range(double min, double max);
std::string signal_note(const adapters::can::DbcSignal& signal, const Observation& seen,
                        bool range_taken, const std::string& logs);
std::string stale_message(const std::string& message, std::int64_t period_ns, double factor);
std::string alarms_note(double stale_factor);
// The error of logs that match no message: what they hold and what the DBCs expect.
models::Diagnostics no_match(const DbcProjectRequest& request, const LogSurvey& survey,
                             const std::vector<adapters::can::Database>& databases);
// The error of DBCs (and logs) that leave no group: only counters, checksums and
// multiplexor switches, or logs whose frames decode none of the other signals.
models::Diagnostics nothing_to_show(const DbcProjectRequest& request, const GeneratedProject& out);
// The header and the comments above the bus, the groups and the first anchor of each
// block.
void annotate(GeneratedProject& out, const std::vector<MessagePlan>& plans,
              const adapters::can::Decoder& decoder, const LogSurvey* survey, Canvas::Kind canvas,
              bool interface_from_logs, const DbcProjectRequest& request);

}  // namespace fovea::runtime::authoring::detail
