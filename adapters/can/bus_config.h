#pragma once
// [[bus]]: one CAN bus of a project (reference: docs/project-file.md): the demo vehicle
// simulated on CAN, or a SocketCAN interface with the DBC files that decode it. The
// project loader fills it; the SocketCAN source runs on it (socketcan_source.h).
// Plain data: any thread.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "models/location.h"

namespace fovea::adapters::can {

struct BusConfig {
    enum class Kind { Sim, SocketCan };

    models::Location where;
    std::string name;
    Kind kind = Kind::Sim;
    // kind = "sim"
    std::uint64_t seed = 1;
    double speed = 1.0;  // 0 = as fast as possible
    // kind = "socketcan" (kind = "sim": the DBC the vehicle is encoded with, if not the bundled
    // one)
    std::string interface;
    std::vector<std::filesystem::path> dbc;
    bool fd = false;        // receive CAN FD frames too
    bool transmit = false;  // listen-only unless the project says so
    bool j1939 = false;
    bool record = true;  // recorded whenever recording is on ([record], --record)

    bool operator==(const BusConfig&) const = default;
};

}  // namespace fovea::adapters::can
