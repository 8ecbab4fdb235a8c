#include "runtime/detail/can_buses.h"

#include <fmt/format.h>

#include "adapters/can/bus_signals.h"
#include "adapters/can/decoder.h"
#include "adapters/can/socketcan_source.h"

namespace fovea::runtime::detail {

namespace {

// The bus's own signals: event driven (they change when the bus says so), never stale.
bool add_health_signals(const adapters::can::BusConfig& bus, models::SignalRegistry& registry,
                        models::Diagnostics& diagnostics, adapters::can::BusHealthSignals& out) {
    struct Entry {
        const char* suffix;
        double min, max;
        const char* description;
        models::SignalId* id;
    } entries[] = {
        {"bus_state", 0, 3,
         "CAN fault confinement: 0 error-active, 1 warning, 2 error-passive, 3 bus-off",
         &out.bus_state},
        {"tx_errors", 0, 255, "transmit error counter, as the controller reports it",
         &out.tx_errors},
        {"rx_errors", 0, 255, "receive error counter, as the controller reports it",
         &out.rx_errors},
        {"frames_dropped", 0, 1e18, "frames the kernel dropped for Fovea (receive queue full)",
         &out.frames_dropped},
    };
    for (auto& e : entries) {
        auto id = registry.add({.name = bus.name + "." + e.suffix,
                                .min = e.min,
                                .max = e.max,
                                .source = bus.name,
                                .description = e.description,
                                .group = bus.name});
        if (!id) {
            diagnostics.error(bus.where,
                              fmt::format("[[bus]] '{}': {}", bus.name, id.error().message));
            return false;
        }
        *e.id = *id;
    }
    return true;
}

// The bus's DBC databases, decoded on the bus's thread into samples stamped with the
// frame's kernel capture time. Signals are named as in a replay (bus_signals.h).
bool add_decoder(const adapters::can::BusConfig& bus, models::SignalRegistry& registry,
                 models::Diagnostics& diagnostics, adapters::can::SocketCanConfig& config) {
    namespace can = adapters::can;
    std::vector<can::Database> databases;
    models::Diagnostics dbc_problems;
    for (const auto& path : bus.dbc)
        if (auto db = can::load_dbc(path, dbc_problems)) databases.push_back(std::move(*db));
    auto decoder = std::make_shared<can::Decoder>(
        std::move(databases), can::DecoderOptions{.j1939 = bus.j1939}, &dbc_problems);
    diagnostics.append(dbc_problems);
    if (dbc_problems.has_errors() || decoder->databases().size() != bus.dbc.size()) {
        diagnostics.error(bus.where,
                          fmt::format("[[bus]] '{}': its DBC files have errors (above)", bus.name));
        return false;
    }
    auto ids = can::register_bus_signals(*decoder, bus.name, registry);
    if (!ids) {
        diagnostics.error(bus.where,
                          fmt::format("[[bus]] '{}': {}", bus.name, ids.error().message));
        return false;
    }
    config.signals = *ids;
    // Captured by the decode function only, which runs on the bus's thread alone.
    struct State {
        std::shared_ptr<can::Decoder> decoder;
        std::vector<models::SignalId> ids;
        std::vector<can::DecodedValue> values;
    };
    auto state = std::make_shared<State>(State{decoder, std::move(*ids), {}});
    state->values.resize(decoder->max_signals());
    config.decode = [state](const can::CanFrame& f, std::vector<models::Sample>& out) {
        const std::size_t n = state->decoder->decode(f, state->values);
        for (std::size_t i = 0; i < n; ++i) {
            const can::DecodedValue& v = state->values[i];
            out.push_back({f.t_ns, v.value, state->ids[v.signal], v.quality});
        }
    };
    return true;
}

}  // namespace

std::unique_ptr<adapters::Source> make_socketcan_source(
    const adapters::can::BusConfig& bus, std::uint16_t bus_index, const Project& project,
    const std::optional<std::filesystem::path>& record_dir, models::SignalRegistry& registry,
    models::Diagnostics& diagnostics) {
    adapters::can::SocketCanConfig config;
    config.name = bus.name;
    config.interface = bus.interface;
    config.bus_index = bus_index;
    config.fd = bus.fd;
    config.transmit = bus.transmit;
    if (!add_health_signals(bus, registry, diagnostics, config.health)) return nullptr;
    if (!bus.dbc.empty() && !add_decoder(bus, registry, diagnostics, config)) return nullptr;
    if (record_dir && bus.record) {
        auto id = registry.add({.name = bus.name + ".recording",
                                .min = 0,
                                .max = 1,
                                .source = bus.name,
                                .description = "1 while recorded, 0 once recording stopped "
                                               "(disk full)"});
        if (!id) {
            diagnostics.error(bus.where,
                              fmt::format("[[bus]] '{}': {}", bus.name, id.error().message));
            return nullptr;
        }
        config.health.recording = *id;
        adapters::can::RecorderConfig rec = project.record.recorder;
        rec.dir = *record_dir;
        rec.bus = bus.name;
        rec.interface = bus.interface;
        config.record = std::move(rec);
    }
    return std::make_unique<adapters::can::SocketCanSource>(std::move(config));
}

}  // namespace fovea::runtime::detail
