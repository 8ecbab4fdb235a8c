#include "adapters/sparkplug/broker_source.h"

#include <unistd.h>

#include <chrono>

#include <fmt/format.h>

#include "adapters/sparkplug/host_state.h"
#include "adapters/sparkplug/payload.h"
#include "adapters/sparkplug/topic.h"

namespace fovea::adapters::sparkplug {

namespace {

std::int64_t wall_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
}

// 5.6 Rebirth request: NCMD with the boolean metric "Node Control/Rebirth" = true.
std::string rebirth_payload() {
    const std::int64_t now = wall_ns();
    return encode(Payload{.t_ns = now,
                          .metrics = {{.name = "Node Control/Rebirth",
                                       .t_ns = now,
                                       .datatype = DataType::Boolean,
                                       .value = true}}});
}

}  // namespace

BrokerSource::BrokerSource(SparkplugBusConfig config, std::function<void(std::string_view)> log)
    : log_(std::move(log)), state_(std::move(config)) {}

models::Expected<std::unique_ptr<BrokerSource>, std::string> BrokerSource::create(
    SparkplugBusConfig config, std::function<void(std::string_view)> log) {
    std::unique_ptr<BrokerSource> source(new BrokerSource(std::move(config), std::move(log)));
    BrokerSource* self = source.get();
    const SparkplugBusConfig& c = self->state_.config();
    // Unique per process: a second client with the same id would push this one off.
    const std::string client_id = fmt::format("fovea-host-{}-{}-{}", c.group, c.name, ::getpid());
    auto client = MqttClient::create(
        c.connection, client_id,
        {.connected = [self] { self->on_connected(); },
         .disconnected = [self](std::string_view reason) { self->on_disconnected(reason); },
         .message = [self](std::string_view topic,
                           std::span<const std::uint8_t> bytes) { self->on_message(topic, bytes); },
         .published = {}});
    if (!client) return models::unexpected(std::move(client).error());
    source->client_ = std::move(*client);
    if (!c.host_id.empty())
        source->client_->set_will(
            {state_topic(c.host_id), state_payload(false, wall_ns()), 1, true});
    return source;
}

BrokerSource::~BrokerSource() {
    stop();
}

models::Expected<void, std::string> BrokerSource::discover(models::SignalRegistry& registry,
                                                           models::Diagnostics& diagnostics) {
    const SparkplugBusConfig& c = state_.config();
    counters_.set_state(LinkState::Connecting);
    if (auto started = client_->start(); !started)
        return models::unexpected(std::move(started).error());
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::nanoseconds(c.discovery_ns);
    std::unique_lock lock(mutex_);
    changed_.wait_until(lock, deadline, [&] { return connected_ && state_.all_listed_born(); });
    if (!connected_)
        return models::unexpected(
            fmt::format("cannot reach the broker {} within {} s{}", c.connection.broker,
                        static_cast<double>(c.discovery_ns) / 1e9,
                        connect_error_.empty() ? "" : " (" + connect_error_ + ")"));
    state_.register_signals(registry, diagnostics);
    discovering_ = false;
    GroupActions actions;
    for (const Early& e : early_) state_.on_message(e.topic, e.bytes, wall_ns(), actions);
    early_.clear();
    act(actions);
    return {};
}

void BrokerSource::start(models::SampleSink& sink) {
    std::lock_guard lock(mutex_);
    sink_ = &sink;
    deliver();
}

void BrokerSource::stop() {
    {
        std::lock_guard lock(mutex_);
        if (stopping_) return;
        stopping_ = true;
    }
    if (client_) client_->stop();  // joins the network thread: no callback after this
    std::lock_guard lock(mutex_);
    sink_ = nullptr;
    counters_.set_state(LinkState::Stopped);
}

GroupStats BrokerSource::stats() const {
    std::lock_guard lock(mutex_);
    return state_.stats();
}

std::vector<NodeSignals> BrokerSource::node_signals() const {
    std::lock_guard lock(mutex_);
    return state_.node_signals();
}

void BrokerSource::on_connected() {
    const SparkplugBusConfig& c = state_.config();
    if (c.nodes.empty()) {
        client_->subscribe(group_filter(c.group), 0);
    } else {
        for (const std::string& node : c.nodes) {
            client_->subscribe(fmt::format("{}/{}/+/{}", kNamespace, c.group, node), 0);
            client_->subscribe(fmt::format("{}/{}/+/{}/+", kNamespace, c.group, node), 0);
        }
    }
    if (!c.host_id.empty())
        client_->publish(state_topic(c.host_id), state_payload(true, wall_ns()), 1, true);
    std::lock_guard lock(mutex_);
    connected_ = true;
    counters_.set_state(LinkState::Up);
    if (log_) log_(fmt::format("sparkplug '{}': connected to {}", c.name, c.connection.broker));
    GroupActions actions;
    state_.on_connected(actions);
    act(actions);
    changed_.notify_all();
}

void BrokerSource::on_disconnected(std::string_view reason) {
    std::lock_guard lock(mutex_);
    connect_error_ = std::string(reason);
    if (!connected_) return;  // a failed retry is not another loss
    connected_ = false;
    counters_.set_state(stopping_ ? LinkState::Stopped : LinkState::Down);
    if (stopping_) return;
    counters_.add_errors();
    counters_.set_last_error(
        fmt::format("broker {}: {}", state_.config().connection.broker, reason));
    if (log_)
        log_(fmt::format("sparkplug '{}': lost the broker ({}); reconnecting", state_.config().name,
                         reason));
    GroupActions actions;
    state_.on_connection_lost(wall_ns(), actions);
    act(actions);
}

void BrokerSource::on_message(std::string_view topic, std::span<const std::uint8_t> bytes) {
    std::lock_guard lock(mutex_);
    counters_.add_frames();
    GroupActions actions;
    const std::uint64_t bad_before = state_.stats().bad_payloads;
    if (discovering_) early_.push_back({std::string(topic), {bytes.begin(), bytes.end()}});
    state_.on_message(topic, bytes, wall_ns(), actions);
    if (state_.stats().bad_payloads != bad_before) counters_.add_errors();
    act(actions);
    changed_.notify_all();
}

void BrokerSource::act(GroupActions& actions) {
    const SparkplugBusConfig& c = state_.config();
    for (const std::string& node : actions.rebirth)
        client_->publish(node_topic(c.group, MessageType::NCmd, node), rebirth_payload(), 0);
    for (const std::string& line : actions.log)
        if (log_) log_(fmt::format("sparkplug '{}': {}", c.name, line));
    deliver();
}

void BrokerSource::deliver() {
    if (!sink_) return;
    state_.take_ready(batch_);
    if (batch_.empty()) return;
    if (sink_->push(batch_))
        counters_.add_samples(batch_.size());
    else
        counters_.add_dropped(batch_.size());
    batch_.clear();
}

}  // namespace fovea::adapters::sparkplug
