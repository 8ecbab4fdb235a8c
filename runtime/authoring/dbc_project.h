#pragma once
// A complete project for a CAN bus from its DBC files (`fovea new`, and `fovea open
// --dbc` / `replay --dbc` / `render --dbc` in memory; issue #20, item 1):
//   - one SocketCAN bus, listen-only, named after its interface, with the DBCs;
//   - one [[group]] per message with a signal worth showing: counters and checksums
//     (bookkeeping.h) and multiplexor switches are decoded but not shown; caption = the
//     message name, labels = the signal names; levels from what the signals are
//     (instrument_choice.h);
//   - with logs: only the messages that occur in them (and their signals that did),
//     [[signal]] tables with the observed range where the DBC's is empty or degenerate
//     and the observed period where the DBC has no cycle time, and a low-priority stale
//     alarm per group whose period is known;
//   - anchors on a grid by sending node (board_placement.h): a 2D board of its own,
//     over the 2D backdrop given, or over the top of the 3D model given;
//   - a comment above each table saying where it came from.
// Thread contract: one thread at a time (reads files; no shared state).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/project.h"
#include "runtime/project_comments.h"

namespace fovea::runtime::authoring {

struct DbcProjectRequest {
    // Where the project will live: its stem names the project, its folder is the one
    // paths are written relative to. May not exist (a project kept in memory).
    std::filesystem::path file;
    std::vector<std::filesystem::path> dbc;
    // The bus's interface; empty: the one the logs name for the most frames that match
    // (so the project replays them), else "can0".
    std::string interface;
    bool fd = false;     // receive CAN FD frames (also set when a DBC has FD messages)
    bool j1939 = false;  // match extended frames by PGN
    std::vector<std::filesystem::path> logs;
    std::optional<std::filesystem::path> model;  // 3D: anchors over its top
    // 2D: anchors over the picture, whose size in pixels the caller measured (Qt reads
    // it, runtime/app/board/backdrop.h). Exclusive with `model`.
    std::optional<std::filesystem::path> backdrop;
    glm::vec2 backdrop_size{0.0f};
};

struct GeneratedProject {
    Project project;
    ProjectComments comments;
    models::Diagnostics warnings;  // the DBCs' warnings, the logs' lines that are not frames
    std::size_t messages = 0;      // in the DBCs
    std::size_t shown = 0;         // signals on instruments
    std::size_t bookkeeping = 0;   // signals left off them
    std::uint64_t log_frames = 0, log_matched = 0;
};

// Errors, each located: a DBC that does not parse or defines no message, a model that
// does not load, a log that cannot be read or matches none of the DBCs' messages, and
// whatever the project's session would refuse.
models::Expected<GeneratedProject, models::Diagnostics> project_from_dbc(
    const DbcProjectRequest& request);

// "12 groups (31 signals shown, 6 counters and checksums left out) from 14 messages ...".
std::string describe(const GeneratedProject& generated);

}  // namespace fovea::runtime::authoring
