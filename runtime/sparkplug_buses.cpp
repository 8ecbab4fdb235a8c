#include "runtime/detail/sparkplug_buses.h"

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

}  // namespace fovea::runtime::detail
