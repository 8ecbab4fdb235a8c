// A clean stop against a real mosquitto, many times over: each session ends with exactly
// one NDEATH, the edge's own (Sparkplug 3.0.0, 5.8 and 6.4.x NDEATH: the edge publishes it
// and then sends MQTT DISCONNECT, which makes the broker discard the will). Before issue
// #23 a stop sometimes closed its socket before the broker had acknowledged that NDEATH:
// the PUBACK of an alarm row counted for it. The broker's reply then met a closed socket
// and the broker, reset, also published the will: two NDEATH for one session.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "adapters/sparkplug/edge_publisher.h"
#include "tests/sparkplug/fixture.h"
#include "tests/sparkplug/subscriber.h"

namespace fovea::testing {
namespace {

using namespace std::chrono_literals;
namespace sp = adapters::sparkplug;

constexpr int kSessions = 200;
constexpr int kAlarmRows = 20;  // QoS 1 rows whose acknowledgements cross the NDEATH's
// Rows the broker has not acknowledged at a loss: past libmosquitto's 20 in flight, so
// after the reconnect their PUBACKs keep coming for a while and the NDEATH queues behind.
constexpr int kUnacknowledgedRows = 2000;

template <class Done>
bool wait_until(Done done, std::chrono::seconds limit) {
    const auto give_up = std::chrono::steady_clock::now() + limit;
    while (!done() && std::chrono::steady_clock::now() < give_up) std::this_thread::sleep_for(5ms);
    return done();
}

// Counts the births and deaths of group "g" on the broker.
class Watcher {
  public:
    explicit Watcher(const Mosquitto& broker)
        : subscriber_(broker.url(), "fovea-stop-test-watcher", "spBv1.0/g/#", 1,
                      [this](std::string_view topic, std::span<const std::uint8_t>) {
                          if (topic.starts_with("spBv1.0/g/NDEATH/")) ++deaths_;
                          if (topic.starts_with("spBv1.0/g/NBIRTH/")) ++births_;
                      }) {}
    bool ready() const { return subscriber_.ready(); }
    int deaths() const { return deaths_.load(); }
    int births() const { return births_.load(); }

  private:
    std::atomic<int> deaths_{0}, births_{0};
    Subscriber subscriber_;  // last: its handler counts into the members above
};

TEST(SparkplugStop, EveryCleanStopEndsItsSessionWithOneDeathAndNoWill) {
    const auto d = scratch() / "stop";
    Mosquitto broker(d / "broker");
    Watcher watcher(broker);
    ASSERT_TRUE(watcher.ready());
    models::SignalRegistry registry;
    for (int i = 0; i < 10; ++i) (void)registry.add({.name = "s" + std::to_string(i)});
    for (int session = 0; session < kSessions; ++session) {
        // A node of its own each time: a reused client id would make the broker take the
        // old session over, which publishes its will for a reason of its own.
        sp::EdgeConfig c{.group = "g", .node = "n" + std::to_string(session)};
        c.connection.broker = broker.url();
        auto edge = sp::EdgePublisher::create(c, registry);
        ASSERT_TRUE(edge) << edge.error();
        ASSERT_TRUE((*edge)->start());
        ASSERT_TRUE((*edge)->wait_born(10'000'000'000));
        std::vector<models::Sample> samples;
        for (models::SignalId s = 0; s < registry.size(); ++s)
            samples.push_back({1'000'000'000 + session, 1.0 * s, s, {}});
        (*edge)->publish(samples);
        for (int row = 0; row < kAlarmRows; ++row)
            (*edge)->publish_alarm("raised,s1,high," + std::to_string(row));
        (*edge)->stop();
        EXPECT_EQ((*edge)->stats().alarm_events, static_cast<std::uint64_t>(kAlarmRows));
    }
    // The broker publishes a will as soon as it sees the socket go: a moment is enough.
    const auto give_up = std::chrono::steady_clock::now() + 10s;
    while ((watcher.deaths() < kSessions || watcher.births() < kSessions) &&
           std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(10ms);
    std::this_thread::sleep_for(500ms);
    EXPECT_EQ(watcher.births(), kSessions);
    EXPECT_EQ(watcher.deaths(), kSessions);
}

// libmosquitto keeps the QoS 1 messages the broker had not acknowledged over a reconnect
// and sends them again after the CONNACK (lib/messages_mosq.c, message__reconnect_reset(),
// message__retry_check()), at most 20 at a time: their PUBACKs come in the new connection
// and must not stand in for a stop's NDEATH. Before the mend a loss set the count to 0, one
// such PUBACK ended the stop's wait, and DISCONNECT went with the rest of the rows and the
// NDEATH still queued behind them: the rows were lost, and the death came from the will.
TEST(SparkplugStop, AStopAfterAReconnectWaitsForTheRowsSentAgainBeforeItsDeath) {
    const auto d = scratch() / "stop-reconnect";
    Mosquitto broker(d / "broker");
    models::SignalRegistry registry;
    (void)registry.add({.name = "s0"});
    sp::EdgeConfig c{.group = "g", .node = "n"};
    c.connection.broker = broker.url();
    auto created = sp::EdgePublisher::create(c, registry);
    ASSERT_TRUE(created) << created.error();
    sp::EdgePublisher& edge = **created;
    ASSERT_TRUE(edge.start());
    ASSERT_TRUE(edge.wait_born(10'000'000'000));
    broker.pause();  // what goes now stays unacknowledged
    for (int row = 0; row < kUnacknowledgedRows; ++row)
        edge.publish_alarm("raised,s0,high," + std::to_string(row));
    ASSERT_TRUE(wait_until(
        [&] { return edge.stats().alarm_events == std::uint64_t{kUnacknowledgedRows}; }, 10s));
    broker.kill();
    ASSERT_TRUE(wait_until([&] { return edge.stats().connection_losses == 1; }, 10s));
    broker.start();
    Watcher watcher(broker);
    std::atomic<int> rows{0};
    Subscriber alarms(broker.url(), "fovea-stop-test-alarms", "fovea/alarms/#", 1,
                      [&](std::string_view, std::span<const std::uint8_t>) { ++rows; });
    ASSERT_TRUE(watcher.ready() && alarms.ready());
    // Reconnected and born again (libmosquitto's backoff: 1 s): stop at once, while the rows
    // sent again are still being acknowledged.
    ASSERT_TRUE(wait_until([&] { return edge.stats().births == 2; }, 20s));
    edge.stop();
    EXPECT_TRUE(wait_until([&] { return rows.load() >= kUnacknowledgedRows; }, 10s))
        << rows.load() << " of " << kUnacknowledgedRows << " rows reached the broker";
    EXPECT_TRUE(wait_until([&] { return watcher.deaths() >= 1; }, 10s));
    std::this_thread::sleep_for(500ms);  // a will would come now
    EXPECT_EQ(watcher.deaths(), 1);
}

}  // namespace
}  // namespace fovea::testing
