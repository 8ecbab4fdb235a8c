#include "adapters/can/bus_signals.h"

#include <limits>
#include <map>

namespace fovea::adapters::can {

models::Expected<std::vector<models::SignalId>> register_bus_signals(
    const Decoder& decoder, std::string_view bus, models::SignalRegistry& registry) {
    std::map<std::string_view, int> uses;
    for (std::uint32_t i = 0; i < decoder.signal_count(); ++i) ++uses[decoder.signal(i).def->name];
    std::vector<models::SignalId> ids;
    ids.reserve(decoder.signal_count());
    for (std::uint32_t i = 0; i < decoder.signal_count(); ++i) {
        const auto& s = *decoder.signal(i).def;
        const auto& m = *decoder.signal(i).message;
        std::string name = uses[s.name] == 1 ? s.name : m.name + "." + s.name;
        if (registry.find(name)) name = std::string(bus) + "." + m.name + "." + s.name;
        models::SignalInfo info;
        info.name = name;
        info.unit = s.unit;
        if (s.min != 0 || s.max != 0) info.min = s.min, info.max = s.max;
        info.source = std::string(bus);
        info.expected_period_ns = m.cycle_time_ns;
        info.description = s.comment;
        info.group = m.name;
        auto id = registry.add(std::move(info));
        if (!id) return models::unexpected(id.error());
        ids.push_back(*id);
    }
    return ids;
}

}  // namespace fovea::adapters::can
