#pragma once
// A test's own MQTT subscriber on a broker (review finding D3): an MqttClient connected
// (waiting at most 10 s), subscribed to one topic filter, each message handed to a
// callback on the client's network thread. For tests that watch what reaches the broker
// (stop_test.cpp's deaths, e2e_bench.cpp's NDATA times).

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "adapters/sparkplug/mqtt_client.h"

namespace fovea::testing {

class Subscriber {
  public:
    using OnMessage =
        std::function<void(std::string_view topic, std::span<const std::uint8_t> payload)>;

    // Returns once connected and subscribed (or after 10 s without a connection: ready()
    // says which).
    Subscriber(const std::string& broker_url, const std::string& client_id,
               const std::string& filter, int qos, OnMessage on_message);
    ~Subscriber();
    Subscriber(const Subscriber&) = delete;
    Subscriber& operator=(const Subscriber&) = delete;

    bool ready() const { return client_ && connected_.load(); }

  private:
    std::unique_ptr<adapters::sparkplug::MqttClient> client_;
    std::atomic<bool> connected_{false};
    OnMessage on_message_;
};

}  // namespace fovea::testing
