#include "adapters/sparkplug/topic.h"

#include <array>

namespace fovea::adapters::sparkplug {

namespace {
constexpr std::array<std::string_view, 8> kTypeNames = {"NBIRTH", "NDEATH", "NDATA", "NCMD",
                                                        "DBIRTH", "DDEATH", "DDATA", "DCMD"};

// The next level of `rest`, consumed with its separator.
std::string_view next_level(std::string_view& rest) {
    const auto slash = rest.find('/');
    const std::string_view level = rest.substr(0, slash);
    rest = slash == std::string_view::npos ? std::string_view{} : rest.substr(slash + 1);
    return level;
}
}  // namespace

std::string_view to_string(MessageType t) {
    return kTypeNames[static_cast<std::size_t>(t)];
}

bool valid_id(std::string_view id) {
    return !id.empty() && id.find_first_of("/+#") == std::string_view::npos;
}

std::optional<Topic> parse_topic(std::string_view topic) {
    std::string_view rest = topic;
    if (next_level(rest) != kNamespace || rest.empty()) return std::nullopt;
    Topic t;
    t.group = std::string(next_level(rest));
    const std::string_view type = next_level(rest);
    std::size_t i = 0;
    while (i < kTypeNames.size() && kTypeNames[i] != type) ++i;
    if (i == kTypeNames.size()) return std::nullopt;  // STATE and the like: not a node's
    t.type = static_cast<MessageType>(i);
    t.node = std::string(next_level(rest));
    const bool device_message = t.type >= MessageType::DBirth;
    if (device_message) t.device = std::string(next_level(rest));
    if (!rest.empty() || !valid_id(t.group) || !valid_id(t.node) ||
        (device_message && !valid_id(t.device)))
        return std::nullopt;
    return t;
}

std::string node_topic(std::string_view group, MessageType type, std::string_view node) {
    std::string out(kNamespace);
    out.append("/").append(group).append("/").append(to_string(type)).append("/").append(node);
    return out;
}

std::string group_filter(std::string_view group) {
    return std::string(kNamespace) + "/" + std::string(group) + "/#";
}

std::string alarm_topic(std::string_view group, std::string_view node) {
    return "fovea/alarms/" + std::string(group) + "/" + std::string(node);
}

std::string status_topic(std::string_view group, std::string_view node) {
    return "fovea/status/" + std::string(group) + "/" + std::string(node);
}

}  // namespace fovea::adapters::sparkplug
