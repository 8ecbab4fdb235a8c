#include "adapters/sparkplug/edge_publisher.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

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
// Buffered NDATA sent again and not yet acknowledged: the resend rate's window.
constexpr std::size_t kMaxResendInFlight = 16;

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
    if (!edge->config_.buffer_dir.empty()) {
        if (!(edge->config_.resend_rate > 0))
            return models::unexpected("the resend rate must be more than 0 messages a second");
        auto buffer = DiskBuffer::open(
            {.dir = edge->config_.buffer_dir, .capacity_bytes = edge->config_.buffer_bytes});
        if (!buffer) return models::unexpected(std::move(buffer).error());
        edge->buffer_ = std::move(*buffer);
    }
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
        const std::int64_t now = steady_ns();
        stop_by_ns_ = drain_ns > std::numeric_limits<std::int64_t>::max() - now
                          ? std::numeric_limits<std::int64_t>::max()
                          : now + drain_ns;
        stopping_ = true;
        wake_.notify_all();
        drained_.notify_all();
    }
    thread_.join();
    // A clean end (5.8): the NDEATH the will would have sent, then DISCONNECT, which makes
    // the broker discard the will. Only once the broker has acknowledged the NDEATH (and what
    // went before it): a reply that finds the socket closed makes the broker's side reset,
    // and a broker that sees the reset before it reads the DISCONNECT publishes the will
    // too, a second NDEATH.
    if (connected_.load()) {
        std::unique_lock lock(mutex_);
        // Counted with mutex_ held (the threaded client only queues it), so its PUBACK's
        // handler, which takes mutex_, finds it.
        if (auto sent = client_->publish(
                node_topic(config_.group, MessageType::NDeath, config_.node), death_payload(), 1))
            qos1_in_flight_.push_back(*sent);
        const auto until =
            std::chrono::steady_clock::now() +
            std::chrono::nanoseconds(std::min<std::int64_t>(drain_ns, 5'000'000'000));
        drained_.wait_until(lock, until, [&] { return in_flight() <= 0 || !connected_.load(); });
    }
    client_->stop();
}

void EdgePublisher::publish(std::span<const models::Sample> samples) {
    std::unique_lock lock(mutex_);
    // Connected: wait for room (back-pressure). Away: keep the newest backlog_limit.
    const std::size_t room = std::min(config_.backlog_limit, config_.max_batch * kMaxInFlight * 4);
    drained_.wait(lock, [&] { return stopping_ || !can_send() || pending_.size() < room; });
    const bool late = !can_send();
    const std::int64_t now = steady_ns();
    for (const models::Sample& s : samples) {
        if (s.signal >= last_.size()) continue;  // a data-time mark, not a sample
        last_[s.signal] = s;
        pending_.push_back({s, late, now});
    }
    while (pending_.size() > config_.backlog_limit) {
        pending_.pop_front();
        ++stats_.backlog_dropped;
    }
    if (pending_.size() < config_.max_batch) return;
    // A full batch goes from this thread: waking the publishing thread for it cost a
    // scheduling delay per batch, the largest part of the edge's share of the latency on a
    // loaded machine (issue #23). Only while the publishing thread is not sending itself
    // (the seq numbers must leave in order, 7.2) and has nothing to do first.
    if (!sending_ && can_send() && born_ && !birth_wanted_ && !loss_pending_ && !stopping_) {
        sending_ = true;
        while (can_send() && born_ && in_flight() < kMaxInFlight &&
               pending_.size() >= config_.max_batch)
            if (!publish_batch(lock)) break;
        sending_ = false;
    }
    wake_.notify_one();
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
    if (buffer_) s.buffer = buffer_->stats();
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
    // libmosquitto drops the QoS 0 packets still queued when it reconnects, with no callback
    // (lib/connect.c, mosquitto__reconnect(): packet__cleanup_all()); QoS 1 ones it keeps.
    qos0_in_flight_ = 0;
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

void EdgePublisher::on_published(int mid) {
    std::lock_guard lock(mutex_);
    const auto resent = std::find_if(resent_unacked_.begin(), resent_unacked_.end(),
                                     [&](const Resent& r) { return r.mid == mid; });
    if (resent != resent_unacked_.end()) {
        buffer_->acknowledge(resent->record);
        stats_.acknowledged_samples += resent->samples;
        resent_unacked_.erase(resent);
        wake_.notify_all();
        return;
    }
    const auto live = std::find_if(live_unacked_.begin(), live_unacked_.end(),
                                   [&](const Unacked& u) { return u.mid == mid; });
    if (live != live_unacked_.end()) {
        stats_.acknowledged_samples += live->samples;
        live_unacked_.erase(live);
    }
    const auto forgotten = std::find(forgotten_resends_.begin(), forgotten_resends_.end(), mid);
    if (forgotten != forgotten_resends_.end()) {
        forgotten_resends_.erase(forgotten);  // rewound at the loss: it goes again anyway
        return;
    }
    const auto qos1 = std::find(qos1_in_flight_.begin(), qos1_in_flight_.end(), mid);
    if (qos1 != qos1_in_flight_.end())
        qos1_in_flight_.erase(qos1);
    else if (qos0_in_flight_ > 0)
        --qos0_in_flight_;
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
    ++qos0_in_flight_;  // before it is handed over: on_published() counts it down
    lock.unlock();
    auto sent = client_->publish(topic, bytes, 0);
    lock.lock();
    if (!sent) {
        if (qos0_in_flight_ > 0) --qos0_in_flight_;
        return false;
    }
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
    // With a buffer: QoS 1, and mutex_ held, so the PUBACK's handler finds the message id
    // (libmosquitto's threaded client only queues the packet here, no callback runs).
    if (!buffer_) {
        ++qos0_in_flight_;
        lock.unlock();
    }
    auto sent = client_->publish(topic, bytes, buffer_ ? 1 : 0);
    if (!buffer_) lock.lock();
    if (sent && buffer_) {
        live_unacked_.push_back({*sent, bytes, static_cast<std::uint32_t>(n)});
        qos1_in_flight_.push_back(*sent);
    }
    if (!sent) {
        if (!buffer_ && qos0_in_flight_ > 0) --qos0_in_flight_;
        seq_ = static_cast<std::uint8_t>(seq_ - 1);
        return false;
    }
    const std::int64_t wall = steady_ns();
    for (std::size_t i = 0; i < n; ++i) {
        if (!buffer_) sent_.push_back({wall, pending_.front().sample});
        pending_.pop_front();
    }
    while (!sent_.empty() && (sent_.front().wall_ns < wall - config_.resend_ns ||
                              sent_.size() > config_.backlog_limit))
        sent_.pop_front();
    ++stats_.data_messages;
    stats_.samples += n;
    stats_.historical += historical;
    drained_.notify_all();
    return true;
}

void EdgePublisher::requeue_after_loss() {
    if (buffer_) {
        // What the broker acknowledged is delivered; the rest goes to the buffer.
        spill_unacked();
        for (const Resent& r : resent_unacked_) forgotten_resends_.push_back(r.mid);
        resent_unacked_.clear();
        buffer_->rewind();
        return;
    }
    // What went out just before the loss may never have reached a reader: send it again,
    // oldest first, ahead of what waited meanwhile.
    const std::int64_t now = steady_ns();
    for (auto it = sent_.rbegin(); it != sent_.rend(); ++it)
        pending_.push_front({it->sample, true, now});
    sent_.clear();
    for (Pending& p : pending_) p.historical = true;
    while (pending_.size() > config_.backlog_limit) {
        pending_.pop_front();
        ++stats_.backlog_dropped;
    }
}

bool EdgePublisher::batch_due(std::int64_t now) const {
    return pending_.size() >= config_.max_batch || stopping_ ||
           now - pending_.front().queued_ns >= config_.batch_ns;
}

std::int64_t EdgePublisher::next_wake_ns(std::int64_t now) const {
    std::int64_t wake = now + config_.batch_ns;
    // Only when the batch can go then (else a due batch would spin the thread): sent, or
    // with a buffer spilled while the broker is away; on_published() and on_connected()
    // wake the thread when that changes.
    const bool can_take =
        (can_send() && born_ && in_flight() < kMaxInFlight) || (buffer_ && !can_send());
    // A batch that publish() left full (this thread was sending) goes now.
    if (can_take && pending_.size() >= config_.max_batch) return now;
    if (can_take && !pending_.empty())
        wake = std::min(wake, pending_.front().queued_ns + config_.batch_ns);
    return wake;
}

void EdgePublisher::run() {
    std::unique_lock lock(mutex_);
    while (true) {
        sending_ = false;  // publish() may send full batches while this thread sleeps
        // Not a fixed tick: a tick that fell just before a batch's time would keep it
        // waiting almost two batch intervals (issue #23, the latency's tail).
        wake_.wait_until(lock, std::chrono::steady_clock::time_point(
                                   std::chrono::nanoseconds(next_wake_ns(steady_ns()))));
        wake_.wait(lock, [&] { return !sending_; });
        sending_ = true;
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
            // mutex_ held, as for the NDEATH: counted until its PUBACK, so a stop waits for it.
            auto sent = client_->publish(alarm_topic(config_.group, config_.node), row, 1);
            if (sent) {
                ++stats_.alarm_events;
                qos1_in_flight_.push_back(*sent);
            }
        }
        while (can_send() && born_ && !status_.empty()) {
            const std::string row = std::move(status_.front());
            status_.pop_front();
            auto sent = client_->publish(status_topic(config_.group, config_.node), row, 1);
            if (sent) qos1_in_flight_.push_back(*sent);
        }
        while (can_send() && born_ && !pending_.empty() && in_flight() < kMaxInFlight) {
            if (!batch_due(steady_ns())) break;
            if (!publish_batch(lock)) break;
        }
        if (buffer_ && !can_send()) spill_pending();
        if (buffer_ && can_send() && born_) resend_due();
        // Stopping: everything sent and acknowledged, or the drain time is up (once up, live
        // data still goes while connected; the buffer keeps the rest for the next start).
        const bool sent_all = can_send() && pending_.empty() && alarms_.empty() && buffer_drained();
        const bool time_up =
            steady_ns() > stop_by_ns_ && (!can_send() || (pending_.empty() && alarms_.empty()));
        if (stopping_ && (sent_all || time_up)) {
            if (buffer_) {
                spill_unacked();
                spill_pending();
                buffer_->sync();
            }
            return;
        }
    }
}

bool EdgePublisher::buffer_drained() const {
    return !buffer_ || (buffer_->empty() && live_unacked_.empty());
}

void EdgePublisher::store(const Payload& payload) {
    RecordSpan span{.samples = static_cast<std::uint32_t>(payload.metrics.size())};
    for (const Metric& m : payload.metrics) {
        const std::int64_t t = m.t_ns.value_or(0);
        if (span.first_ns == 0 || t < span.first_ns) span.first_ns = t;
        span.last_ns = std::max(span.last_ns, t);
    }
    std::string bytes;
    encode(payload, bytes);
    auto appended = buffer_->append(bytes, span);
    if (!appended) {
        // A full or broken disk: the samples are lost, and said so.
        stats_.backlog_dropped += span.samples;
        stats_.last_error = appended.error();
        fmt::print(stderr, "fovea edge: {}; {} samples lost\n", appended.error(), span.samples);
        return;
    }
    if (appended->messages == 0) return;
    status_.push_back(fmt::format(
        "buffer_overflow,{:.6f},{:.6f},{},{}", static_cast<double>(appended->first_ns) / 1e9,
        static_cast<double>(appended->last_ns) / 1e9, appended->messages, appended->samples));
    fmt::print(stderr,
               "fovea edge: the buffer {} is full: dropped its oldest {} messages with {} "
               "samples from {:.3f} s to {:.3f} s (data time)\n",
               config_.buffer_dir.string(), appended->messages, appended->samples,
               static_cast<double>(appended->first_ns) / 1e9,
               static_cast<double>(appended->last_ns) / 1e9);
}

void EdgePublisher::spill_pending() {
    while (!pending_.empty()) {
        if (!batch_due(steady_ns())) return;
        // No seq: it gets one when it is sent (7.2); historical from the start (6.4.5).
        Payload data{.t_ns = wall_ns()};
        const std::size_t n = std::min(pending_.size(), config_.max_batch);
        data.metrics.reserve(n);
        for (std::size_t i = 0; i < n; ++i) {
            const models::Sample& s = pending_.front().sample;
            data.metrics.push_back({.alias = s.signal,
                                    .t_ns = s.t_ns,
                                    .value = s.value,
                                    .is_historical = true,
                                    .quality = s.quality});
            pending_.pop_front();
        }
        store(data);
        drained_.notify_all();
    }
}

void EdgePublisher::spill_unacked() {
    for (const Unacked& u : live_unacked_) {
        auto payload =
            decode({reinterpret_cast<const std::uint8_t*>(u.payload.data()), u.payload.size()});
        if (!payload) continue;  // our own encoding: cannot happen
        payload->seq.reset();
        for (Metric& m : payload->metrics) m.is_historical = true;
        store(*payload);
    }
    live_unacked_.clear();  // their ids stay in qos1_in_flight_: libmosquitto sends them again
}

void EdgePublisher::resend_due() {
    const auto interval = static_cast<std::int64_t>(1e9 / config_.resend_rate);
    const std::int64_t now = steady_ns();
    // An idle buffer saves up no burst.
    next_resend_ns_ = std::max(next_resend_ns_, now - interval);
    const std::string topic = node_topic(config_.group, MessageType::NData, config_.node);
    std::string bytes;
    while (next_resend_ns_ <= now && resent_unacked_.size() < kMaxResendInFlight) {
        auto record = buffer_->next();
        if (!record) {
            stats_.last_error = record.error();
            return;
        }
        if (!*record) return;
        auto payload = decode({reinterpret_cast<const std::uint8_t*>((*record)->payload.data()),
                               (*record)->payload.size()});
        if (!payload) {  // the CRC held, so not torn: a record of some other program
            buffer_->acknowledge((*record)->id);
            continue;
        }
        seq_ = static_cast<std::uint8_t>(seq_ + 1);
        payload->seq = seq_;
        payload->t_ns = wall_ns();
        encode(*payload, bytes);
        // mutex_ held, as in publish_batch(): the PUBACK must find the message id.
        auto sent = client_->publish(topic, bytes, 1);
        if (!sent) {
            seq_ = static_cast<std::uint8_t>(seq_ - 1);
            buffer_->rewind();  // again after the reconnect
            return;
        }
        const std::uint32_t n = (*record)->span.samples;
        resent_unacked_.push_back({*sent, (*record)->id, n});
        ++stats_.resent_messages;
        stats_.resent_samples += n;
        ++stats_.data_messages;
        stats_.samples += n;
        stats_.historical += n;
        next_resend_ns_ += interval;
    }
}

}  // namespace fovea::adapters::sparkplug
