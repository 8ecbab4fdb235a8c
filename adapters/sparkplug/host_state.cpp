#include "adapters/sparkplug/host_state.h"

#include <nlohmann/json.hpp>

#include "adapters/sparkplug/topic.h"

namespace fovea::adapters::sparkplug {

std::string state_topic(std::string_view host_id) {
    return std::string(kNamespace) + "/STATE/" + std::string(host_id);
}

std::string state_payload(bool online, std::int64_t wall_ns) {
    return nlohmann::json{{"online", online}, {"timestamp", wall_ns / 1'000'000}}.dump();
}

std::optional<bool> parse_state_online(std::string_view payload) {
    const auto json = nlohmann::json::parse(payload, nullptr, false);
    if (json.is_discarded() || !json.is_object()) return std::nullopt;
    const auto online = json.find("online");
    if (online == json.end() || !online->is_boolean()) return std::nullopt;
    return online->get<bool>();
}

}  // namespace fovea::adapters::sparkplug
