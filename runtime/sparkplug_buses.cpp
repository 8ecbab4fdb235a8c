#include "runtime/detail/sparkplug_buses.h"

#include <algorithm>
#include <cstdio>

#include <fmt/format.h>

namespace fovea::runtime::detail {

std::unique_ptr<adapters::sparkplug::BrokerSource> make_sparkplug_source(
    const adapters::sparkplug::SparkplugBusConfig& bus, models::SignalRegistry& registry,
    models::Diagnostics& diagnostics) {
    namespace sparkplug = adapters::sparkplug;
    auto source = sparkplug::BrokerSource::create(
        bus, [](std::string_view line) { fmt::print(stderr, "fovea: {}\n", line); });
    if (!source) {
        diagnostics.error(bus.where, fmt::format("[[bus]] '{}': {}", bus.name, source.error()));
        return nullptr;
    }
    const std::size_t before = registry.size();
    if (auto found = (*source)->discover(registry, diagnostics); !found) {
        diagnostics.error(bus.where, fmt::format("[[bus]] '{}': {}", bus.name, found.error()));
        return nullptr;
    }
    if (registry.size() == before)
        // A warning, not an error: a control room may start before its edges (it learns
        // no signals then). Said here because a session that was made keeps no warnings.
        fmt::print(
            stderr, "{}\n",
            models::Diagnostic{.level = models::Diagnostic::Level::Warning,
                               .file = bus.where.file,
                               .line = bus.where.line,
                               .column = bus.where.column,
                               .message = fmt::format("[[bus]] '{}': no node of group '{}' "
                                                      "was born within {} s, so it defines "
                                                      "no signals",
                                                      bus.name, bus.group,
                                                      static_cast<double>(bus.discovery_ns) / 1e9)}
                .str());
    return std::move(*source);
}

std::vector<adapters::sparkplug::NodeSignals> recorded_node_signals(
    const adapters::sparkplug::SparkplugBusConfig& bus, const models::SignalRegistry& registry) {
    std::vector<adapters::sparkplug::NodeSignals> nodes;
    for (const std::string& node : bus.nodes) nodes.push_back({node, {}});
    for (models::SignalId id = 0; id < registry.size(); ++id) {
        const models::SignalInfo& info = registry.info(id);
        if (info.source != "project") continue;  // a bus or device defines it
        std::string node;
        if (bus.nodes.empty()) {
            const auto dot = info.name.find('.');
            if (dot == std::string::npos || dot == 0) continue;
            node = info.name.substr(0, dot);
        } else {
            for (const std::string& n : bus.nodes)
                if (n.size() > node.size() && info.name.size() > n.size() + 1 &&
                    info.name.starts_with(n) && info.name[n.size()] == '.')
                    node = n;
            if (node.empty()) continue;
        }
        auto it =
            std::find_if(nodes.begin(), nodes.end(), [&](const auto& n) { return n.node == node; });
        if (it == nodes.end()) it = nodes.insert(nodes.end(), {node, {}});
        it->signals.push_back(id);
    }
    std::erase_if(nodes, [](const auto& n) { return n.signals.empty(); });
    return nodes;
}

}  // namespace fovea::runtime::detail
