#pragma once
// The primary host application's STATE message (Eclipse Sparkplug 3.0.0, 5.2 and
// 6.4.1 "STATE"): spBv1.0/STATE/HOST_ID, retained, QoS 1, a UTF-8 JSON payload
// {"online": true|false, "timestamp": MS}. The control room publishes it (online on
// connect, offline as its will); an edge configured for that host publishes only while
// the host is online, so nothing is sent into a broker nobody reads. Pure functions:
// any thread.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace fovea::adapters::sparkplug {

std::string state_topic(std::string_view host_id);
std::string state_payload(bool online, std::int64_t wall_ns);
// Nullopt when the payload is not a STATE object with a boolean "online".
std::optional<bool> parse_state_online(std::string_view payload);

}  // namespace fovea::adapters::sparkplug
