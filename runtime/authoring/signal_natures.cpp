#include "runtime/authoring/signal_natures.h"

#include <map>

#include "adapters/can/dbc.h"
#include "adapters/can/decoder.h"
#include "runtime/authoring/detail/message_groups.h"

namespace fovea::runtime::authoring {

namespace can = adapters::can;

std::vector<SignalNature> signal_natures(const Project& project,
                                         const models::SignalRegistry& registry,
                                         std::span<const std::string> signals) {
    std::map<std::string, SignalNature, std::less<>> from_dbc;
    for (const auto& bus : project.buses) {
        if (bus.kind != can::BusConfig::Kind::SocketCan || bus.dbc.empty()) continue;
        std::vector<can::Database> databases;
        for (const auto& path : bus.dbc) {
            models::Diagnostics ignored;  // the session that built `registry` read these
            if (auto db = can::load_dbc(path, ignored)) databases.push_back(std::move(*db));
        }
        const can::Decoder decoder(std::move(databases), can::DecoderOptions{.j1939 = bus.j1939});
        const auto names = detail::registry_names(decoder, bus.name, registry);
        for (std::uint32_t i = 0; i < decoder.signal_count() && i < names.size(); ++i)
            if (!names[i].empty()) from_dbc[names[i]] = detail::nature_of(*decoder.signal(i).def);
    }
    std::vector<SignalNature> natures;
    for (const auto& name : signals) {
        if (auto found = from_dbc.find(name); found != from_dbc.end()) {
            natures.push_back(found->second);
            continue;
        }
        SignalNature n;
        if (auto id = registry.find(name)) n.unit = registry.info(*id).unit;
        natures.push_back(std::move(n));
    }
    return natures;
}

}  // namespace fovea::runtime::authoring
