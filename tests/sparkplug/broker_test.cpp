// The whole path through a real broker: `fovea edge` processes publish through Debian's
// mosquitto into a control room (`fovea run` on a project with [[bus]] kind =
// "sparkplug"), compared with direct replays of the same logs; faults of the broker,
// of an edge and of the sequence.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "tests/sparkplug/fixture.h"

namespace fovea::testing {
namespace {

using namespace std::chrono_literals;

// A control room's rows of one node, checked against a direct replay: the same samples
// in the same order, then one Bad/no-communication row per signal (the edge's NDEATH
// when its replay ended); `skip_bad` leaves out Bad rows in between (a broker outage).
void expect_same_samples(const std::vector<std::string>& control, const Direct& direct,
                         bool skip_bad) {
    std::vector<std::string> rows, tail;
    for (const auto& row : control) {
        const bool bad = field(row, 4) == "bad/no_communication";
        if (bad) {
            tail.push_back(row);
            continue;
        }
        if (!skip_bad) {
            EXPECT_TRUE(tail.empty()) << "a Bad row before " << row;
        }
        tail.clear();
        rows.push_back(row);
    }
    ASSERT_EQ(rows.size(), direct.samples.size());
    for (std::size_t i = 0; i < rows.size(); ++i)
        ASSERT_EQ(rows[i], direct.samples[i]) << "row " << i;
    EXPECT_EQ(tail.size(), 41u);  // the demo vehicle's signals, Bad after the NDEATH
}

class BrokerTest : public ::testing::Test {
  protected:
    std::filesystem::path dir(const std::string& name) {
        const auto d = scratch() / name;
        std::filesystem::create_directories(d);
        return d;
    }
    std::unique_ptr<Process> control_room(const std::filesystem::path& d, const ControlRoom& c) {
        auto project = control_room_project(d / "ctl.toml", c);
        auto p = std::make_unique<Process>(
            std::vector<std::string>{kFovea, "run", "--headless", project.string(), "--samples",
                                     (d / "ctl.csv").string(), "--alarms",
                                     (d / "ctl_alarms.csv").string()},
            d / "ctl.out");
        EXPECT_TRUE(p->wait_output("sparkplug 'plant': connected to", 20s)) << p->output();
        return p;
    }
};

TEST_F(BrokerTest, ThreeEdgesThroughOneBrokerEqualDirectReplaysPerNode) {
    const auto d = dir("three");
    Mosquitto broker(d / "broker");
    const std::vector<std::string> nodes = {"a", "b", "c"};
    auto ctl =
        control_room(d, {.url = broker.url(), .nodes = nodes, .extra = "discovery = \"60s\""});
    Process alarms_seen({"mosquitto_sub", "-h", "127.0.0.1", "-p", std::to_string(broker.port()),
                         "-q", "1", "-v", "-t", "fovea/alarms/fleet/#"},
                        d / "alarm_topic.txt");
    // Subscribed once a message published now reaches it (a fixed wait lost the edges' first
    // row, stamped at the replay's first frame, on a loaded machine).
    bool subscribed = false;
    for (int attempt = 0; attempt < 100 && !subscribed; ++attempt) {
        Process probe({"mosquitto_pub", "-h", "127.0.0.1", "-p", std::to_string(broker.port()),
                       "-q", "1", "-t", "fovea/alarms/fleet/probe", "-m", "subscribed"},
                      d / "probe.out");
        probe.wait_for(10s);
        std::this_thread::sleep_for(100ms);
        subscribed = slurp(d / "alarm_topic.txt").find("fovea/alarms/fleet/probe subscribed") !=
                     std::string::npos;
    }
    ASSERT_TRUE(subscribed) << slurp(d / "alarm_topic.txt");
    std::vector<std::unique_ptr<Process>> edges;
    for (std::size_t i = 0; i < nodes.size(); ++i)
        edges.push_back(std::make_unique<Process>(
            edge_command(broker.url(), nodes[i],
                         {"--log", demo_log(static_cast<int>(i) + 1, 120).string(), "--speed",
                          "max", "--primary-host", "ctl"}),
            d / ("edge-" + nodes[i] + ".out")));
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        EXPECT_TRUE(edges[i]->wait_for(120s)) << edges[i]->output();
        EXPECT_EQ(edges[i]->exit_code(), 0) << edges[i]->output();
        EXPECT_TRUE(ctl->wait_output("node '" + nodes[i] + "' offline (NDEATH", 60s))
            << ctl->output();
    }
    EXPECT_EQ(ctl->kill(SIGINT), 0) << ctl->output();
    alarms_seen.kill(SIGTERM);
    const auto control = sample_rows(d / "ctl.csv");
    const auto journal = csv_rows(d / "ctl_alarms.csv");
    const std::string alarm_topic = slurp(d / "alarm_topic.txt");
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        SCOPED_TRACE("node " + nodes[i]);
        const Direct direct =
            direct_replay(demo_log(static_cast<int>(i) + 1, 120), "three-" + nodes[i]);
        ASSERT_GT(direct.samples.size(), 100'000u);
        expect_same_samples(node_samples(control, nodes[i]), direct, false);
        const auto expected = node_journal(direct.journal, nodes[i], direct.end_s, false);
        EXPECT_GE(expected.size(), 5u);
        EXPECT_EQ(node_journal(journal, nodes[i], direct.end_s, true), expected);
        // The edge's own journal, row by row on its alarm topic.
        std::size_t on_topic = 0;
        for (const auto& row : direct.journal)
            on_topic += alarm_topic.find("fovea/alarms/fleet/" + nodes[i] + " " + row + "\n") !=
                        std::string::npos;
        EXPECT_EQ(on_topic, direct.journal.size());
    }
    EXPECT_NE(ctl->output().find("3 births, 3 deaths"), std::string::npos) << ctl->output();
}

TEST_F(BrokerTest, BrokerKilledAndRestartedMidRunLosesNoSample) {
    const auto d = dir("restart");
    Mosquitto broker(d / "broker");
    auto ctl = control_room(d, {.url = broker.url(), .nodes = {"a"}, .alarms = false});
    Process edge(
        edge_command(broker.url(), "a",
                     {"--log", demo_log(4, 60).string(), "--speed", "6", "--primary-host", "ctl"}),
        d / "edge.out");
    ASSERT_TRUE(ctl->wait_output("node 'a' online", 30s)) << ctl->output();
    std::this_thread::sleep_for(3s);
    broker.kill();
    ASSERT_TRUE(ctl->wait_output("lost the broker", 10s)) << ctl->output();
    std::this_thread::sleep_for(2s);
    broker.start();
    EXPECT_TRUE(edge.wait_for(90s)) << edge.output();
    EXPECT_EQ(edge.exit_code(), 0) << edge.output();
    EXPECT_TRUE(ctl->wait_output("node 'a' offline (NDEATH", 30s)) << ctl->output();
    EXPECT_EQ(ctl->kill(SIGINT), 0) << ctl->output();
    EXPECT_NE(edge.output().find("1 connection losses"), std::string::npos) << edge.output();

    const auto rows = node_samples(sample_rows(d / "ctl.csv"), "a");
    const Direct direct = direct_replay(demo_log(4, 60), "restart");
    expect_same_samples(rows, direct, true);
    // Bad for every signal once, at the loss, then Good again with the data sent late.
    std::size_t bad = 0, good_after = 0;
    double bad_at = -1;
    for (const auto& row : rows) {
        if (field(row, 4) == "bad/no_communication" && bad_at < 0)
            bad_at = std::stod(field(row, 0));
        if (field(row, 4) == "bad/no_communication" && std::stod(field(row, 0)) == bad_at) ++bad;
        if (bad_at >= 0 && field(row, 4) == "good") ++good_after;
    }
    EXPECT_EQ(bad, 41u);
    EXPECT_GT(bad_at, 5.0);
    EXPECT_LT(bad_at, direct.end_s - 5.0);
    EXPECT_GT(good_after, 1000u);
    EXPECT_NE(ctl->output().find("historical"), std::string::npos);
}

TEST_F(BrokerTest, EdgeKilledIsBadWithinOneAndAHalfKeepalives) {
    const auto d = dir("kill");
    Mosquitto broker(d / "broker");
    auto ctl = control_room(d, {.url = broker.url(), .nodes = {"a"}, .alarms = false});
    Process edge(edge_command(broker.url(), "a", {"--speed", "1", "--keepalive", "5s"}),
                 d / "edge.out");
    ASSERT_TRUE(ctl->wait_output("node 'a' online", 30s)) << ctl->output();
    std::this_thread::sleep_for(1500ms);
    const auto killed = std::chrono::steady_clock::now();
    edge.kill(SIGKILL);
    ASSERT_TRUE(ctl->wait_output("node 'a' offline (NDEATH", 15s)) << ctl->output();
    const auto took = std::chrono::steady_clock::now() - killed;
    // 1.5 x 5 s (the least libmosquitto allows) by MQTT 3.1.1 3.1.2.10; the broker
    // checks keepalives about once a second.
    EXPECT_LT(took, 7500ms + 1500ms);
    EXPECT_EQ(ctl->kill(SIGINT), 0) << ctl->output();
    const auto rows = node_samples(sample_rows(d / "ctl.csv"), "a");
    ASSERT_GE(rows.size(), 41u);
    for (std::size_t i = rows.size() - 41; i < rows.size(); ++i)
        EXPECT_EQ(field(rows[i], 4), "bad/no_communication") << rows[i];
}

// An edge that hangs without closing its socket (SIGSTOP: no FIN, no pings, as a cut
// network looks): only the broker's keepalive check can find it.
TEST_F(BrokerTest, EdgeThatHangsIsBadWhenItsKeepaliveRunsOut) {
    const auto d = dir("hang");
    Mosquitto broker(d / "broker");
    auto ctl = control_room(d, {.url = broker.url(), .nodes = {"a"}, .alarms = false});
    Process edge(edge_command(broker.url(), "a", {"--speed", "1", "--keepalive", "5s"}),
                 d / "edge.out");
    ASSERT_TRUE(ctl->wait_output("node 'a' online", 30s)) << ctl->output();
    std::this_thread::sleep_for(1500ms);
    const auto stopped = std::chrono::steady_clock::now();
    ::kill(edge.pid(), SIGSTOP);
    ASSERT_TRUE(ctl->wait_output("node 'a' offline (NDEATH", 20s)) << ctl->output();
    const auto took = std::chrono::steady_clock::now() - stopped;
    // Not before one keepalive has passed unanswered. MQTT 3.1.1 3.1.2.10 asks the broker
    // for 1.5 x 5 s, but mosquitto 2.0.11 takes 9.2 to 10.2 s here (measured with
    // mosquitto_sub alone as well), so the bound is 2 x keepalive with 2 s for the
    // control room on a loaded machine.
    EXPECT_GT(took, 4s);
    EXPECT_LT(took, 12s);
    EXPECT_EQ(ctl->kill(SIGINT), 0) << ctl->output();
}

TEST_F(BrokerTest, SequenceGapMakesTheNodeUncertainAndRebornAtOnce) {
    const auto d = dir("gap");
    Mosquitto broker(d / "broker");
    auto ctl = control_room(d, {.url = broker.url(), .nodes = {"a"}, .alarms = false});
    Process edge(edge_command(broker.url(), "a", {"--speed", "1"}), d / "edge.out");
    ASSERT_TRUE(ctl->wait_output("node 'a' online", 30s)) << ctl->output();
    std::this_thread::sleep_for(1500ms);
    // An NDATA with a seq that cannot be next, made by protoc from text, sent by
    // mosquitto_pub: to the control room it looks like lost messages.
    const auto proto_dir = kSource / "adapters/sparkplug";
    write_text(d / "gap.txt", "timestamp: 1\nseq: 200\n");
    ASSERT_EQ(std::system(("protoc --encode=org.eclipse.tahu.protobuf.Payload -I" +
                           proto_dir.string() + " sparkplug_b.proto < " + (d / "gap.txt").string() +
                           " > " + (d / "gap.bin").string())
                              .c_str()),
              0);
    ASSERT_EQ(std::system(("mosquitto_pub -h 127.0.0.1 -p " + std::to_string(broker.port()) +
                           " -t spBv1.0/fleet/NDATA/a -f " + (d / "gap.bin").string())
                              .c_str()),
              0);
    ASSERT_TRUE(ctl->wait_output("seq 200 where", 10s)) << ctl->output();
    std::this_thread::sleep_for(1500ms);
    edge.kill(SIGINT);
    EXPECT_TRUE(ctl->wait_output("node 'a' offline (NDEATH", 10s)) << ctl->output();
    EXPECT_EQ(ctl->kill(SIGINT), 0) << ctl->output();
    EXPECT_NE(edge.output().find("2 births (1 asked for)"), std::string::npos) << edge.output();
    EXPECT_NE(ctl->output().find("1 seq gaps"), std::string::npos) << ctl->output();
    // Uncertain from the gap until the rebirth, Good after it.
    const auto rows = node_samples(sample_rows(d / "ctl.csv"), "a");
    std::size_t first_uncertain = rows.size(), good_after = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        if (field(rows[i], 4) == "uncertain/last_usable" && first_uncertain == rows.size())
            first_uncertain = i;
        if (first_uncertain < i && field(rows[i], 4) == "good") ++good_after;
    }
    ASSERT_LT(first_uncertain, rows.size());
    EXPECT_GT(first_uncertain, 100u);
    EXPECT_GT(good_after, 100u);
}

}  // namespace
}  // namespace fovea::testing
