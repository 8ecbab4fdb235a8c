#pragma once
// Shelving survives a restart (ISA-18.2: shelving is recorded; OPC UA Part 9, 5.8.17:
// the alarm manager recovers the shelved state after a restart). The file is a small
// tab-separated text file, replaced atomically (written beside, then renamed) each
// time an alarm is shelved or unshelved, so a kill never leaves half a file.
// Thread contract: the alarm engine calls these on the engine thread; plain functions.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/alarms/alarm_state.h"

namespace fovea::runtime::alarms {

struct ShelvedRecord {
    std::string alarm;
    ShelveKind kind = ShelveKind::Timed;
    std::int64_t until_ns = 0;  // timed: data time the shelving ends
    bool active = false;        // one-shot: the condition was active when saved
    std::int64_t shelved_at_ns = 0;
    std::string user;
    std::string reason;
};

// A missing file is no shelving. Malformed lines are errors "file:line:col: ...";
// an error-free file gives its records in file order.
models::Expected<std::vector<ShelvedRecord>, models::Diagnostics> load_shelving(
    const std::filesystem::path& file);

// Replaces the file with `records`. Returns an empty string, or what went wrong.
std::string save_shelving(const std::filesystem::path& file,
                          const std::vector<ShelvedRecord>& records);

}  // namespace fovea::runtime::alarms
