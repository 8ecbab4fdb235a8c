#include "tests/sparkplug/subscriber.h"

#include <chrono>
#include <thread>

namespace fovea::testing {

using namespace std::chrono_literals;

Subscriber::Subscriber(const std::string& broker_url, const std::string& client_id,
                       const std::string& filter, int qos, OnMessage on_message)
    : on_message_(std::move(on_message)) {
    adapters::sparkplug::ConnectionConfig c;
    c.broker = broker_url;
    auto client = adapters::sparkplug::MqttClient::create(
        c, client_id,
        {.connected = [this] { connected_ = true; },
         .message = [this](std::string_view topic,
                           std::span<const std::uint8_t> bytes) { on_message_(topic, bytes); }});
    if (!client) return;
    client_ = std::move(*client);
    (void)client_->start();
    const auto give_up = std::chrono::steady_clock::now() + 10s;
    while (!connected_.load() && std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(5ms);
    (void)client_->subscribe(filter, qos);
    // No SUBACK callback in MqttClient: a moment for the SUBSCRIBE to be through.
    std::this_thread::sleep_for(200ms);
}

Subscriber::~Subscriber() {
    if (client_) client_->stop();
}

}  // namespace fovea::testing
