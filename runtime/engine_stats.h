#pragma once
// The engine's counters, as Engine::stats() returns them and the window's status bar
// shows them (through runtime/session_view.h, without the engine itself).
// Plain values: any thread.

#include <cstdint>

#include "runtime/ingest_queue.h"

namespace fovea::runtime {

struct EngineStats {
    IngestStats ingest;
    std::uint64_t appended = 0;
    std::uint64_t unknown_signal = 0;  // an adapter bug: the id is not registered
    std::uint64_t out_of_order = 0;    // older than the signal's newest sample
    std::uint64_t steps = 0;
    std::int64_t data_time_ns = 0;
};

}  // namespace fovea::runtime
