#pragma once
// [[bus]] kind = "sparkplug": a control room's view of one Sparkplug B group on an MQTT
// broker (reference: docs/project-file.md). The project loader fills it; the broker
// source runs on it (broker_source.h). Plain data: any thread.

#include <cstdint>
#include <string>
#include <vector>

#include "adapters/sparkplug/connection.h"
#include "models/location.h"

namespace fovea::adapters::sparkplug {

struct SparkplugBusConfig {
    // Whose clock data time follows. Wall: the edges are live, their samples carry wall
    // time, and staleness runs on the control room's clock. Data: the edges replay logs;
    // the nodes' samples are merged in time order and data time follows them, as a
    // replay of the same logs would.
    enum class TimeBase { Wall, Data };

    models::Location where;
    std::string name;
    ConnectionConfig connection;  // broker, username, password_file, ca_file, keepalive
    std::string group;
    std::vector<std::string> nodes;  // empty: every node of the group
    // The primary host id this control room announces with STATE (host_state.h); edges
    // started with --primary-host ID publish only while it is online. Empty: none.
    std::string host_id;
    TimeBase time = TimeBase::Wall;
    // How long to wait at start for the nodes' births (every listed node, else this
    // long), which define the signals.
    std::int64_t discovery_ns = 3'000'000'000;

    bool operator==(const SparkplugBusConfig&) const = default;
};

}  // namespace fovea::adapters::sparkplug
