#pragma once
// The edge's half of Sparkplug B (Eclipse Sparkplug 3.0.0, chapter 5 and 6): one edge
// node that publishes every signal of a registry.
// - NBIRTH on every (re)connect and on an NCMD "Node Control/Rebirth" (5.6): each signal
//   a Double metric with its name, alias (the signal id), unit, range, expected period
//   and description, plus "bdSeq" and "Node Control/Rebirth";
// - NDATA: samples batched by alias, each with its time and quality (payload.h), at most
//   `max_batch` per message and none waiting longer than `batch_ns` (measured from when
//   publish() took it); publish() sends a full batch itself, the publishing thread the
//   rest when its oldest sample is due;
// - NDEATH with the session's bdSeq as the MQTT will (5.3), and published before a clean
//   stop;
// - seq 0 on a birth, then +1 (mod 256) per message (7.2);
// - the alarm journal's rows on alarm_topic(), QoS 1; its own events (a buffer overflow)
//   on status_topic(), QoS 1.
// With a primary host (5.2), births and data wait until its STATE says online.
// While the broker cannot be reached (or the host is offline), samples wait in memory (at most
// `backlog_limit`, the oldest dropped beyond and counted); after the next birth they and the
// samples published in the `resend_ns` before the loss (they may have died in the broker) are sent
// again as historical (6.4.5 is_historical). The control room drops what it already has by time.
// With a buffer folder (store and forward, disk_buffer.h) instead: NDATA goes at QoS 1 and
// counts as delivered only with its PUBACK; while the broker is away (or the host offline)
// batches are appended to the buffer, and so are NDATA sent but not acknowledged when the
// connection went; after the next birth the buffer is sent oldest first as historical, at
// most `resend_rate` messages a second, beside the live data. The buffer outlives the process.
// Thread contract: publish() and publish_alarm() from any thread (the engine's);
// start()/stop() from the owner; stats() from any thread.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "adapters/sparkplug/connection.h"
#include "adapters/sparkplug/disk_buffer.h"
#include "adapters/sparkplug/mqtt_client.h"
#include "models/expected.h"
#include "models/sample.h"
#include "models/signal_registry.h"

namespace fovea::adapters::sparkplug {

struct Payload;

struct EdgeConfig {
    ConnectionConfig connection;
    std::string group;
    std::string node;
    // Publish only while this primary host's STATE says online (host_state.h); empty:
    // whenever connected.
    std::string primary_host;
    std::int64_t batch_ns = 10'000'000;      // a sample waits at most this long for its NDATA
    std::size_t max_batch = 1000;            // metrics per NDATA
    std::size_t backlog_limit = 10'000'000;  // samples kept while the broker is away
    std::int64_t resend_ns = 2'000'000'000;  // sent again after a loss of the connection
    // Store and forward: empty, the in-memory backlog above.
    std::filesystem::path buffer_dir;
    std::uint64_t buffer_bytes = 1ull << 30;
    double resend_rate = 200;  // buffered NDATA messages a second
};

struct EdgeStats {
    std::uint64_t births = 0;  // NBIRTH messages (first, reconnects, rebirths)
    std::uint64_t rebirth_requests = 0;
    std::uint64_t data_messages = 0;    // NDATA
    std::uint64_t samples = 0;          // samples in NDATA (historical ones included)
    std::uint64_t historical = 0;       // samples sent again or late, as historical
    std::uint64_t backlog_dropped = 0;  // samples lost to a full backlog
    std::uint64_t alarm_events = 0;
    std::uint64_t connects = 0;
    std::uint64_t connection_losses = 0;
    std::uint64_t bad_commands = 0;  // NCMD payloads that do not parse
    std::uint64_t host_offline = 0;  // times the primary host went offline
    std::uint64_t bd_seq = 0;        // of the current session
    // Store and forward (with a buffer folder).
    std::uint64_t acknowledged_samples = 0;  // in NDATA the broker acknowledged (PUBACK)
    std::uint64_t resent_messages = 0;       // NDATA sent from the buffer
    std::uint64_t resent_samples = 0;
    DiskBufferStats buffer;
    std::string last_error;  // why the broker refused or dropped us, last time
};

class EdgePublisher {
  public:
    // `registry` must outlive the publisher; every signal in it is a metric.
    static models::Expected<std::unique_ptr<EdgePublisher>, std::string> create(
        EdgeConfig config, const models::SignalRegistry& registry);
    ~EdgePublisher();

    // Connects (in the background; an unreachable broker is retried) and starts the
    // publishing thread.
    models::Expected<void, std::string> start();
    // Publishes what is pending, then NDEATH, and disconnects. Waits at most `drain_ns`
    // for the broker (or the primary host) to be there and everything to be sent and, with
    // a buffer, acknowledged; what is left then stays in the buffer (without one, the
    // samples waiting in memory are lost).
    void stop(std::int64_t drain_ns = 5'000'000'000);

    // Queues samples for NDATA. While connected and `backlog_limit` samples wait, it
    // blocks until the network has taken some (a replay at full speed slows to the
    // broker's pace instead of losing samples).
    void publish(std::span<const models::Sample> samples);
    // One alarm journal row (CSV, no line break).
    void publish_alarm(std::string row);

    EdgeStats stats() const;
    // Owner: waits until the first birth went out (connected, and the primary host
    // online), at most `limit_ns`. True when it did.
    bool wait_born(std::int64_t limit_ns);

  private:
    EdgePublisher(EdgeConfig config, const models::SignalRegistry& registry);
    struct Pending {
        models::Sample sample;
        bool historical = false;
        std::int64_t queued_ns = 0;  // steady clock: when publish() took it
    };
    struct Sent {
        std::int64_t wall_ns;
        models::Sample sample;
    };

    void run();
    void on_connected();
    void on_disconnected(std::string_view reason);
    void on_message(std::string_view topic, std::span<const std::uint8_t> bytes);
    void on_published(int mid);
    void lose_readers();  // the connection or the primary host went away (mutex_ held)
    bool can_send() const { return connected_.load() && host_online_; }
    std::string death_payload() const;
    // Publishing thread, with mutex_ held for the queues.
    bool publish_birth(std::unique_lock<std::mutex>& lock);
    bool publish_batch(std::unique_lock<std::mutex>& lock);
    // A batch goes when it is full, or when its oldest sample has waited batch_ns.
    bool batch_due(std::int64_t now) const;
    // When the publishing thread must look again: the oldest pending sample's batch_ns,
    // at the latest batch_ns from `now` (the resend rate, the stop's drain time).
    std::int64_t next_wake_ns(std::int64_t now) const;
    void requeue_after_loss();
    // Store and forward, with mutex_ held.
    void store(const Payload& payload);
    void spill_pending();  // pending_ (all of it when stopping) into the buffer
    void spill_unacked();  // live NDATA the broker did not acknowledge into the buffer
    void resend_due();     // from the buffer, as the rate allows
    bool buffer_drained() const;

    // Live NDATA at QoS 1 until its PUBACK, and buffered records sent again until theirs.
    struct Unacked {
        int mid;
        std::string payload;
        std::uint32_t samples;
    };
    struct Resent {
        int mid;
        RecordId record;
        std::uint32_t samples;
    };

    const EdgeConfig config_;
    const models::SignalRegistry& registry_;
    std::unique_ptr<MqttClient> client_;
    std::thread thread_;

    mutable std::mutex mutex_;
    std::condition_variable wake_;     // the publishing thread
    std::condition_variable drained_;  // publish() waiting for room, stop(), wait_born()
    std::deque<Pending> pending_;
    std::deque<Sent> sent_;  // the last resend_ns of NDATA samples
    std::deque<std::string> alarms_;
    std::deque<std::string> status_;  // rows for status_topic()
    bool stopping_ = false;
    // A thread is sending births or NDATA (mutex_ may be unlocked meanwhile): the publishing
    // thread, or publish() with a full batch. One at a time, so seq leaves in order.
    bool sending_ = false;
    bool host_online_ = true;    // always, without a primary host
    bool born_ = false;          // NBIRTH sent in this connection
    bool birth_wanted_ = false;  // a connect or a rebirth request
    bool loss_pending_ = false;  // the connection was lost: requeue sent_
    std::uint8_t seq_ = 0;
    std::uint64_t bd_seq_ = 0;
    // Messages handed to the client whose on_published() has not come, every one, or a stop
    // would take another's acknowledgement for its NDEATH's. QoS 0 (births, NDATA without a
    // buffer) until written to the socket: libmosquitto drops the unwritten ones with the
    // connection, with no callback, so a loss forgets them. QoS 1 (alarm and status rows,
    // NDATA with a buffer, the NDEATH) by message id until their PUBACK: libmosquitto keeps
    // them over a reconnect and sends them again after the CONNACK (lib/messages_mosq.c,
    // message__reconnect_reset() and message__retry_check()), so a PUBACK can come after a
    // loss, and must not count for a QoS 0 message. Records resent from the buffer count in
    // resent_unacked_, and those a loss forgot in forgotten_resends_.
    int in_flight() const { return qos0_in_flight_ + static_cast<int>(qos1_in_flight_.size()); }
    int qos0_in_flight_ = 0;
    std::vector<int> qos1_in_flight_;
    std::vector<int> forgotten_resends_;
    std::vector<std::optional<models::Sample>> last_;  // per signal, for births
    EdgeStats stats_;
    std::atomic<bool> connected_{false};
    std::unique_ptr<DiskBuffer> buffer_;
    std::deque<Unacked> live_unacked_;
    std::deque<Resent> resent_unacked_;
    std::int64_t next_resend_ns_ = 0;  // steady clock
    std::int64_t stop_by_ns_ = 0;      // steady clock: stop() sends the buffer until then
};

}  // namespace fovea::adapters::sparkplug
