#include "adapters/sparkplug/edge_publisher.h"

#include <chrono>
#include <cmath>

#include "adapters/sparkplug/host_state.h"
#include "adapters/sparkplug/payload.h"
#include "adapters/sparkplug/topic.h"

namespace fovea::adapters::sparkplug {

namespace {

constexpr const char* kRebirth = "Node Control/Rebirth";
constexpr const char* kBdSeq = "bdSeq";
// NDATA handed to libmosquitto but not yet written out: beyond this the publishing
// thread waits, so the client's queue stays short and a slow broker slows the edge.
constexpr int kMaxInFlight = 32;

std::int64_t wall_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
}
std::int64_t steady_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

Metric bd_seq_metric(std::uint64_t bd_seq, std::int64_t now) {
    return {.name = kBdSeq, .t_ns = now, .datatype = DataType::Int64, .value = bd_seq};
}

}  // namespace

EdgePublisher::EdgePublisher(EdgeConfig config, const models::SignalRegistry& registry)
    : config_(std::move(config)), registry_(registry), last_(registry.size()) {}

models::Expected<std::unique_ptr<EdgePublisher>, std::string> EdgePublisher::create(
    EdgeConfig config, const models::SignalRegistry& registry) {
    if (!valid_id(config.group) || !valid_id(config.node))
        return models::unexpected("group and node must be non-empty and hold none of / + #");
    std::unique_ptr<EdgePublisher> edge(new EdgePublisher(std::move(config), registry));
    EdgePublisher* self = edge.get();
    auto client = MqttClient::create(
        self->config_.connection, "fovea-edge-" + self->config_.group + "-" + self->config_.node,
        {.connected = [self] { self->on_connected(); },
         .disconnected = [self](std::string_view why) { self->on_disconnected(why); },
         .message = [self](std::string_view topic,
                           std::span<const std::uint8_t> bytes) { self->on_message(topic, bytes); },
         .published = [self](int mid) { self->on_published(mid); }});
    if (!client) return models::unexpected(std::move(client).error());
    edge->client_ = std::move(*client);
    edge->host_online_ = edge->config_.primary_host.empty();
    edge->client_->set_will(
        {node_topic(edge->config_.group, MessageType::NDeath, edge->config_.node),
         edge->death_payload(), 1});
    return edge;
}

EdgePublisher::~EdgePublisher() {
    stop(0);
}

std::string EdgePublisher::death_payload() const {
    // 6.4.x NDEATH: only the bdSeq of the session it ends, no seq.
    return encode(Payload{.t_ns = wall_ns(), .metrics = {bd_seq_metric(bd_seq_, wall_ns())}});
}

models::Expected<void, std::string> EdgePublisher::start() {
    thread_ = std::thread([this] { run(); });
    return client_->start();
}

void EdgePublisher::stop(std::int64_t drain_ns) {
    if (!thread_.joinable()) return;
    {
        std::unique_lock lock(mutex_);
        stopping_ = true;
        wake_.notify_all();
        drained_.notify_all();
    }
    thread_.join();
    // A clean end (5.8): the NDEATH the will would have sent, then disconnect.
    if (connected_.load()) {
        auto mid = client_->publish(node_topic(config_.group, MessageType::NDeath, config_.node),
                                    death_payload(), 1);
        std::unique_lock lock(mutex_);
        const auto until = std::chrono::steady_clock::now() + std::chrono::nanoseconds(drain_ns);
        if (mid) ++in_flight_;
        drained_.wait_until(lock, until, [&] { return in_flight_ <= 0 || !connected_.load(); });
    }
    client_->stop();
}

void EdgePublisher::publish(std::span<const models::Sample> samples) {
    std::unique_lock lock(mutex_);
    // Connected: wait for room (back-pressure). Away: keep the newest backlog_limit.
    const std::size_t room = std::min(config_.backlog_limit, config_.max_batch * kMaxInFlight * 4);
    drained_.wait(lock, [&] { return stopping_ || !can_send() || pending_.size() < room; });
    const bool late = !can_send();
    if (pending_.empty()) oldest_pending_ns_ = steady_ns();
    for (const models::Sample& s : samples) {
        if (s.signal >= last_.size()) continue;  // a data-time mark, not a sample
        last_[s.signal] = s;
        pending_.push_back({s, late});
    }
    while (pending_.size() > config_.backlog_limit) {
        pending_.pop_front();
        ++stats_.backlog_dropped;
    }
    if (pending_.size() >= config_.max_batch) wake_.notify_one();
}

void EdgePublisher::publish_alarm(std::string row) {
    std::lock_guard lock(mutex_);
    alarms_.push_back(std::move(row));
    wake_.notify_one();
}

bool EdgePublisher::wait_born(std::int64_t limit_ns) {
    std::unique_lock lock(mutex_);
    return drained_.wait_for(lock, std::chrono::nanoseconds(limit_ns),
                             [&] { return stats_.births > 0; });
}

EdgeStats EdgePublisher::stats() const {
    std::lock_guard lock(mutex_);
    EdgeStats s = stats_;
    s.bd_seq = bd_seq_;
    return s;
}

void EdgePublisher::on_connected() {
    if (!config_.primary_host.empty()) client_->subscribe(state_topic(config_.primary_host), 1);
    client_->subscribe(node_topic(config_.group, MessageType::NCmd, config_.node), 0);
    std::lock_guard lock(mutex_);
    connected_ = true;
    ++stats_.connects;
    birth_wanted_ = host_online_;
    wake_.notify_all();
}

void EdgePublisher::on_disconnected(std::string_view reason) {
    std::lock_guard lock(mutex_);
    if (reason != "disconnected") stats_.last_error = std::string(reason);
    const bool was = connected_.exchange(false);
    // A failed retry is not another loss, nor is the disconnect of a clean stop.
    if (!was || stopping_) return;
    ++stats_.connection_losses;
    lose_readers();
    // 5.3: the next session gets the next bdSeq, and its will says so.
    bd_seq_ = (bd_seq_ + 1) % 256;
    client_->set_will(
        {node_topic(config_.group, MessageType::NDeath, config_.node), death_payload(), 1});
    if (!config_.primary_host.empty()) host_online_ = false;  // until its STATE says again
    drained_.notify_all();
    wake_.notify_all();
}

void EdgePublisher::lose_readers() {
    born_ = false;
    loss_pending_ = true;
    in_flight_ = 0;  // libmosquitto drops unsent QoS 0 messages with the connection
}

void EdgePublisher::on_message(std::string_view topic, std::span<const std::uint8_t> bytes) {
    if (!config_.primary_host.empty() && topic == state_topic(config_.primary_host)) {
        const auto online =
            parse_state_online({reinterpret_cast<const char*>(bytes.data()), bytes.size()});
        std::lock_guard lock(mutex_);
        if (!online) {
            ++stats_.bad_commands;
            return;
        }
        if (*online && !host_online_) birth_wanted_ = true;
        if (!*online && host_online_) {
            ++stats_.host_offline;
            lose_readers();
        }
        host_online_ = *online;
        wake_.notify_all();
        drained_.notify_all();
        return;
    }
    auto payload = decode(bytes);
    std::lock_guard lock(mutex_);
    if (!payload) {
        ++stats_.bad_commands;
        return;
    }
    for (const Metric& m : payload->metrics)
        if (m.name == kRebirth && numeric_value(m.value, DataType::Boolean) == 1.0) {
            ++stats_.rebirth_requests;
            birth_wanted_ = true;
            wake_.notify_all();
        }
}

void EdgePublisher::on_published(int) {
    std::lock_guard lock(mutex_);
    if (in_flight_ > 0) --in_flight_;
    drained_.notify_all();
    wake_.notify_all();
}

bool EdgePublisher::publish_birth(std::unique_lock<std::mutex>& lock) {
    const std::int64_t now = wall_ns();
    Payload birth{.t_ns = now, .seq = 0};
    birth.metrics.reserve(registry_.size() + 2);
    birth.metrics.push_back(bd_seq_metric(bd_seq_, now));
    birth.metrics.push_back(
        {.name = kRebirth, .t_ns = now, .datatype = DataType::Boolean, .value = false});
    for (models::SignalId id = 0; id < registry_.size(); ++id) {
        const models::SignalInfo& info = registry_.info(id);
        Metric m{.name = info.name, .alias = id, .datatype = DataType::Double};
        if (last_[id]) {
            m.t_ns = last_[id]->t_ns;
            m.value = last_[id]->value;
            m.quality = last_[id]->quality;
        } else {
            m.t_ns = now;
            m.is_null = true;
        }
        if (!info.unit.empty()) m.unit = info.unit;
        if (std::isfinite(info.min)) m.low = info.min;
        if (std::isfinite(info.max)) m.high = info.max;
        if (info.expected_period_ns > 0) m.period_ns = info.expected_period_ns;
        if (!info.description.empty()) m.description = info.description;
        birth.metrics.push_back(std::move(m));
    }
    const std::string bytes = encode(birth);
    const std::string topic = node_topic(config_.group, MessageType::NBirth, config_.node);
    lock.unlock();
    auto sent = client_->publish(topic, bytes, 0);
    lock.lock();
    if (!sent) return false;
    ++stats_.births;
    seq_ = 0;
    born_ = true;
    drained_.notify_all();
    return true;
}

bool EdgePublisher::publish_batch(std::unique_lock<std::mutex>& lock) {
    const std::int64_t now = wall_ns();
    seq_ = static_cast<std::uint8_t>(seq_ + 1);
    Payload data{.t_ns = now, .seq = seq_};
    const std::size_t n = std::min(pending_.size(), config_.max_batch);
    data.metrics.reserve(n);
    std::uint64_t historical = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Pending& p = pending_[i];
        data.metrics.push_back({.alias = p.sample.signal,
                                .t_ns = p.sample.t_ns,
                                .value = p.sample.value,
                                .is_historical = p.historical,
                                .quality = p.sample.quality});
        historical += p.historical;
    }
    std::string bytes;
    encode(data, bytes);
    const std::string topic = node_topic(config_.group, MessageType::NData, config_.node);
    ++in_flight_;
    lock.unlock();
    auto sent = client_->publish(topic, bytes, 0);
    lock.lock();
    if (!sent) {
        --in_flight_;
        seq_ = static_cast<std::uint8_t>(seq_ - 1);
        return false;
    }
    const std::int64_t wall = steady_ns();
    for (std::size_t i = 0; i < n; ++i)
        sent_.push_back({wall, pending_.front().sample}), pending_.pop_front();
    while (!sent_.empty() && (sent_.front().wall_ns < wall - config_.resend_ns ||
                              sent_.size() > config_.backlog_limit))
        sent_.pop_front();
    ++stats_.data_messages;
    stats_.samples += n;
    stats_.historical += historical;
    oldest_pending_ns_ = wall;
    drained_.notify_all();
    return true;
}

void EdgePublisher::requeue_after_loss() {
    // What went out just before the loss may never have reached a reader: send it again,
    // oldest first, ahead of what waited meanwhile.
    for (auto it = sent_.rbegin(); it != sent_.rend(); ++it)
        pending_.push_front({it->sample, true});
    sent_.clear();
    for (Pending& p : pending_) p.historical = true;
    while (pending_.size() > config_.backlog_limit) {
        pending_.pop_front();
        ++stats_.backlog_dropped;
    }
}

void EdgePublisher::run() {
    std::unique_lock lock(mutex_);
    const auto batch = std::chrono::nanoseconds(config_.batch_ns);
    while (true) {
        wake_.wait_for(lock, batch);
        if (loss_pending_) {
            requeue_after_loss();
            loss_pending_ = false;
        }
        if (can_send() && birth_wanted_) {
            birth_wanted_ = false;
            if (!publish_birth(lock)) continue;
        }
        while (can_send() && born_ && !alarms_.empty()) {
            const std::string row = std::move(alarms_.front());
            alarms_.pop_front();
            lock.unlock();
            auto sent = client_->publish(alarm_topic(config_.group, config_.node), row, 1);
            lock.lock();
            if (sent) ++stats_.alarm_events;
        }
        while (can_send() && born_ && !pending_.empty() && in_flight_ < kMaxInFlight) {
            const bool full = pending_.size() >= config_.max_batch;
            if (!full && !stopping_ && steady_ns() - oldest_pending_ns_ < config_.batch_ns) break;
            if (!publish_batch(lock)) break;
        }
        if (stopping_ && (!can_send() || (pending_.empty() && alarms_.empty()))) return;
    }
}

}  // namespace fovea::adapters::sparkplug
