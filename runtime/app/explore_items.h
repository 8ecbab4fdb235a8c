#pragma once
// The explore panel's items from logs (issue #22 item 1): the logs replayed through a
// session of the project as fast as the engine takes them, the chosen signals
// resampled on a grid of `period_ns` as they arrive (instruments/explore/grid.h), and
// the items where every one of them has a value. `fovea explore`, `fovea render
// --panel explore` and the replay window's explore dock share it. The calling thread;
// the resampler runs on the engine thread.

#include <cstdint>
#include <memory>
#include <stop_token>
#include <string>
#include <vector>

#include "instruments/explore/item_table.h"
#include "models/expected.h"
#include "runtime/app/replay_setup.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

struct ExploreItems {
    instruments::explore::ItemTable table;
    std::string summary;  // the replay's counts ("replayed ..."), for standard error
    bool clean = true;    // every line of the logs was read
};

// Errors: a signal the project does not have (by name, in order), a replay that cannot be
// set up (its diagnostics), a build stopped through `cancel` (kCancelled, without
// resampling what was read). `interruptible`: Ctrl-C stops the replay (the commands; a
// window's worker thread leaves the signals to the window, and stops the build through
// `cancel` when it closes).
models::Expected<ExploreItems, std::string> replay_items(
    std::unique_ptr<runtime::Session> session_from_logs, const ReplayLogs& logs,
    const std::vector<std::string>& signals, std::int64_t period_ns, bool interruptible = true,
    std::stop_token cancel = {});
inline constexpr const char* kCancelled = "the build of the items was cancelled";

}  // namespace fovea::runtime::app
