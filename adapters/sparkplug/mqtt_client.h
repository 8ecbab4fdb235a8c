#pragma once
// The one place that calls libmosquitto: a client connected to a broker, with its own
// network thread (mosquitto_loop_start) that reconnects by itself with backoff
// (1 s doubling to 10 s). What the edge and the broker source need of MQTT 3.1.1 and
// nothing more.
// Thread contract: publish(), subscribe() and set_will() from any thread; the handlers
// run on the client's network thread and must not call stop().

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "adapters/sparkplug/connection.h"
#include "models/expected.h"

struct mosquitto;

namespace fovea::adapters::sparkplug {

struct MqttHandlers {
    std::function<void()> connected;  // after every successful (re)connect
    // The connection was refused or lost (reason in words); the client retries.
    std::function<void(std::string_view reason)> disconnected;
    std::function<void(std::string_view topic, std::span<const std::uint8_t> payload)> message;
    // A QoS 0 message has been written to the socket, a QoS 1 message acknowledged.
    std::function<void(int message_id)> published;
};

struct MqttWill {
    std::string topic;
    std::string payload;
    int qos = 1;
    bool retain = false;
};

class MqttClient {
  public:
    // Reads the password file and sets up TLS; nothing is connected yet.
    static models::Expected<std::unique_ptr<MqttClient>, std::string> create(
        const ConnectionConfig& config, const std::string& client_id, MqttHandlers handlers);
    ~MqttClient();
    MqttClient(const MqttClient&) = delete;
    MqttClient& operator=(const MqttClient&) = delete;

    // Before start(), or from the `disconnected` handler for the next attempt: the
    // message the broker publishes when this client dies.
    void set_will(const MqttWill& will);
    // Starts the network thread and the first connection attempt.
    models::Expected<void, std::string> start();
    // A clean disconnect (no will), then joins the network thread.
    void stop();

    // The message id (for `published`); an error when not connected or refused.
    models::Expected<int, std::string> publish(std::string_view topic, std::string_view payload,
                                               int qos, bool retain = false);
    models::Expected<void, std::string> subscribe(std::string_view filter, int qos);

  private:
    MqttClient(MqttHandlers handlers, BrokerAddress address, std::int64_t keepalive_ns);
    static void on_connect(mosquitto*, void* self, int rc);
    static void on_disconnect(mosquitto*, void* self, int rc);

    MqttHandlers handlers_;
    BrokerAddress address_;
    int keepalive_s_;
    mosquitto* mosq_ = nullptr;
    bool started_ = false;
    bool refused_ = false;  // the last CONNACK refused us (network thread only)
};

}  // namespace fovea::adapters::sparkplug
