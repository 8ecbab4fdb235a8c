#pragma once
// [[bus]] kind = "sparkplug" as a Source: subscribes to a Sparkplug B group on an MQTT
// broker, learns the nodes' signals from their births before the session builds its
// engine (discover()), then turns their data into samples (group_state.h says how).
// A lost broker connection makes every node Bad; the client reconnects with backoff
// (mqtt_client.h) and asks every node for a rebirth. With `host_id` it is the group's
// primary host and announces itself with STATE (host_state.h).
// Thread contract: discover() and start()/stop() from the owning thread; status() and
// stats() from any thread; the MQTT callbacks run on the client's network thread.

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "adapters/source.h"
#include "adapters/sparkplug/bus_config.h"
#include "adapters/sparkplug/group_state.h"
#include "adapters/sparkplug/mqtt_client.h"
#include "models/diagnostic.h"
#include "models/expected.h"
#include "models/signal_registry.h"

namespace fovea::adapters::sparkplug {

class BrokerSource final : public Source {
  public:
    // `log` receives one line per node state change or problem (any thread).
    static models::Expected<std::unique_ptr<BrokerSource>, std::string> create(
        SparkplugBusConfig config, std::function<void(std::string_view)> log);
    ~BrokerSource() override;

    // Connects and waits for the births (every listed node, or the discovery time),
    // then registers their signals. Messages that arrive meanwhile are kept and
    // delivered after start(). An error when the broker could not be reached.
    models::Expected<void, std::string> discover(models::SignalRegistry& registry,
                                                 models::Diagnostics& diagnostics);

    std::string_view name() const override { return state_.config().name; }
    void start(models::SampleSink& sink) override;
    void stop() override;
    SourceStatus status() const override { return counters_.snapshot(); }
    GroupStats stats() const;
    // After discover(): each node's signals.
    std::vector<NodeSignals> node_signals() const;

  private:
    struct Early {
        std::string topic;
        std::vector<std::uint8_t> bytes;
    };
    BrokerSource(SparkplugBusConfig config, std::function<void(std::string_view)> log);
    void on_connected();
    void on_disconnected(std::string_view reason);
    void on_message(std::string_view topic, std::span<const std::uint8_t> bytes);
    // With mutex_ held: does what the group state asked, hands ready samples to the sink.
    void act(GroupActions& actions);
    void deliver();

    std::function<void(std::string_view)> log_;
    std::unique_ptr<MqttClient> client_;
    SourceCounters counters_;
    mutable std::mutex mutex_;
    std::condition_variable changed_;  // discovery waits on it
    GroupState state_;
    bool connected_ = false;
    bool discovering_ = true;
    std::string connect_error_;
    std::vector<Early> early_;  // messages received while discovering
    models::SampleSink* sink_ = nullptr;
    bool stopping_ = false;
    std::vector<models::Sample> batch_;
};

}  // namespace fovea::adapters::sparkplug
