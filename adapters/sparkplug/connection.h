#pragma once
// How to reach an MQTT broker: what the edge (`fovea edge`) and the control room's
// [[bus]] kind = "sparkplug" share. Plain data: any thread.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "models/expected.h"

namespace fovea::adapters::sparkplug {

struct BrokerAddress {
    bool tls = false;  // mqtts://
    std::string host;
    int port = 1883;

    bool operator==(const BrokerAddress&) const = default;
};

// "mqtt://HOST[:PORT]" (1883) or "mqtts://HOST[:PORT]" (TLS, 8883); the error names
// what is wrong.
models::Expected<BrokerAddress, std::string> parse_broker_url(std::string_view url);

// MQTT's keepalive is whole seconds up to 65535 (MQTT 3.1.1, 3.1.2.10); libmosquitto 2.0
// refuses anything under 5 s (mosquitto_connect: MOSQ_ERR_INVAL).
inline constexpr std::int64_t kMinKeepaliveNs = 5'000'000'000;
inline constexpr std::int64_t kMaxKeepaliveNs = 65'535'000'000'000;
constexpr bool valid_keepalive(std::int64_t ns) {
    return ns >= kMinKeepaliveNs && ns <= kMaxKeepaliveNs && ns % 1'000'000'000 == 0;
}

struct ConnectionConfig {
    std::string broker;                   // the URL as written
    std::string username;                 // empty: none
    std::filesystem::path password_file;  // its first line is the password; empty: none
    std::filesystem::path ca_file;        // mqtts://: the CA the broker's certificate must chain to
                                          // (empty: the system's, /etc/ssl/certs)
    std::int64_t keepalive_ns = 10'000'000'000;  // MQTT keepalive; a dead peer is declared
                                                 // after 1.5 times this (MQTT 3.1.1, 3.1.2.10)

    bool operator==(const ConnectionConfig&) const = default;
};

}  // namespace fovea::adapters::sparkplug
