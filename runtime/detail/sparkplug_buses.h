#pragma once
// From a [[bus]] kind = "sparkplug" table to a BrokerSource whose nodes' births have
// defined their signals NODE.metric in the registry (the source connects here, before
// the engine is built, because the registry is fixed from then on).

#include <memory>
#include <vector>

#include "adapters/sparkplug/broker_source.h"
#include "models/diagnostic.h"
#include "models/signal_registry.h"

namespace fovea::runtime::detail {

// Null after an error (an unreachable broker, a signal name taken), which goes to
// `diagnostics` located at the [[bus]] table. Node events are printed on stderr.
std::unique_ptr<adapters::sparkplug::BrokerSource> make_sparkplug_source(
    const adapters::sparkplug::SparkplugBusConfig& bus, models::SignalRegistry& registry,
    models::Diagnostics& diagnostics);

// A replay of a recorded control-room session has no broker, so no births: the bus's nodes
// are read off the names of the signals [[signal]] tables declare (source "project"), as
// the births named them, NODE.metric, NODE one of the bus's `nodes` (the longest that
// fits) or, without `nodes`, the name up to its first '.'. For the late-data journal.
std::vector<adapters::sparkplug::NodeSignals> recorded_node_signals(
    const adapters::sparkplug::SparkplugBusConfig& bus, const models::SignalRegistry& registry);

}  // namespace fovea::runtime::detail
