// The control room's view of a Sparkplug group, fed message by message (no broker).
#include "adapters/sparkplug/group_state.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "adapters/sparkplug/topic.h"
#include "models/late_sample.h"

namespace fovea::adapters::sparkplug {
namespace {

using models::Quality;
using models::QualityReason;
using models::Sample;

constexpr std::int64_t kWall = 1'800'000'000'000'000'000;

Payload birth(std::uint64_t bd_seq, std::vector<std::string> names) {
    Payload p{.t_ns = kWall, .seq = 0};
    p.metrics.push_back({.name = "bdSeq", .datatype = DataType::Int64, .value = bd_seq});
    p.metrics.push_back(
        {.name = "Node Control/Rebirth", .datatype = DataType::Boolean, .value = false});
    for (std::size_t i = 0; i < names.size(); ++i)
        p.metrics.push_back({.name = names[i],
                             .alias = i,
                             .datatype = DataType::Double,
                             .is_null = true,
                             .unit = "bar",
                             .period_ns = 100'000'000});
    p.metrics.push_back({.name = "label", .alias = 99, .datatype = DataType::String, .value = "x"});
    return p;
}

Payload data(std::uint64_t seq, std::vector<std::pair<std::uint64_t, std::int64_t>> alias_t) {
    Payload p{.t_ns = kWall, .seq = seq};
    for (auto [alias, t] : alias_t)
        p.metrics.push_back({.alias = alias, .t_ns = t, .value = static_cast<double>(t) / 1e6});
    return p;
}

class GroupStateTest : public ::testing::Test {
  protected:
    void make(SparkplugBusConfig::TimeBase time = SparkplugBusConfig::TimeBase::Data,
              std::vector<std::string> nodes = {"a", "b"}) {
        SparkplugBusConfig config;
        config.name = "plant";
        config.group = "g";
        config.nodes = nodes;
        config.time = time;
        state = std::make_unique<GroupState>(config);
        GroupActions ignored;
        for (const auto& n : nodes) send(n, MessageType::NBirth, birth(0, {"p", "q"}), ignored);
        ASSERT_TRUE(state->all_listed_born());
        state->register_signals(registry, diagnostics);
        ASSERT_FALSE(diagnostics.has_errors()) << diagnostics.str();
        for (const auto& n : nodes) send(n, MessageType::NBirth, birth(0, {"p", "q"}), ignored);
    }
    void send(const std::string& node, MessageType type, const Payload& p, GroupActions& out) {
        const std::string wire = encode(p);
        state->on_message(node_topic("g", type, node),
                          {reinterpret_cast<const std::uint8_t*>(wire.data()), wire.size()}, kWall,
                          out);
    }
    std::vector<Sample> ready() {
        std::vector<Sample> out;
        state->take_ready(out);
        return out;
    }
    models::SignalId id(const std::string& name) { return *registry.find(name); }

    models::SignalRegistry registry;
    models::Diagnostics diagnostics;
    std::unique_ptr<GroupState> state;
    GroupActions actions;
};

TEST_F(GroupStateTest, BirthsDefineNumericSignalsNamedNodeDotMetric) {
    make();
    EXPECT_EQ(registry.size(), 4u);  // a.p a.q b.p b.q; not bdSeq, the control or the string
    const auto& info = registry.info(id("b.q"));
    EXPECT_EQ(info.unit, "bar");
    EXPECT_EQ(info.source, "plant");
    EXPECT_EQ(info.expected_period_ns, 100'000'000);
    EXPECT_EQ(state->stats().nodes_online, 2u);
}

TEST_F(GroupStateTest, DataTimeMergesNodesInTimeOrderUpToTheSlowestNode) {
    make();
    send("a", MessageType::NData, data(1, {{0, 10}, {1, 30}}), actions);
    EXPECT_TRUE(ready().empty());  // b may still send something older than 10
    send("b", MessageType::NData, data(1, {{0, 20}}), actions);
    auto out = ready();
    ASSERT_EQ(out.size(), 2u);  // a.p@10, b.p@20; a.q@30 waits for b to pass 30
    EXPECT_EQ(out[0].signal, id("a.p"));
    EXPECT_EQ(out[1].signal, id("b.p"));
    send("b", MessageType::NData, data(2, {{1, 40}}), actions);
    out = ready();
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].t_ns, 30);
    // A death: b no longer holds a back; its last sample and its Bad marks (at 40) come
    // out in time order once a has passed them.
    send("b", MessageType::NDeath,
         Payload{.metrics = {{.name = "bdSeq", .value = std::uint64_t{0}}}}, actions);
    EXPECT_TRUE(ready().empty());
    send("a", MessageType::NData, data(2, {{0, 50}}), actions);
    out = ready();
    ASSERT_EQ(out.size(), 4u);  // b.q@40, b.p and b.q Bad at 40, a.p@50
    EXPECT_EQ(out[0].signal, id("b.q"));
    EXPECT_TRUE(out[1].quality.is_bad() && out[2].quality.is_bad());
    EXPECT_EQ(out[1].t_ns, 40);
    EXPECT_EQ(out[3].signal, id("a.p"));
}

TEST_F(GroupStateTest, SequenceGapMakesTheNodeUncertainAndAsksForARebirth) {
    make();
    send("a", MessageType::NData, data(1, {{0, 10}, {1, 10}}), actions);
    send("a", MessageType::NData, data(4, {{0, 20}}), actions);  // 2 and 3 lost
    EXPECT_EQ(state->stats().seq_gaps, 1u);
    ASSERT_EQ(actions.rebirth, std::vector<std::string>{"a"});
    send("b", MessageType::NData, data(1, {{0, 100}}), actions);
    auto out = ready();
    // a.p@10 a.q@10 good; the gap marks both Uncertain at 10; a.p@20 Uncertain too
    // (b.p@100 waits for a to pass it).
    ASSERT_EQ(out.size(), 5u);
    EXPECT_TRUE(out[0].quality.is_good());
    EXPECT_EQ(out[2].quality, Quality::uncertain(QualityReason::LastUsable));
    EXPECT_EQ(out[2].value, 10.0 / 1e6);  // the last value, kept
    EXPECT_EQ(out[4].t_ns, 20);
    EXPECT_EQ(out[4].quality, Quality::uncertain(QualityReason::LastUsable));
    // The rebirth ends it: data is good again.
    send("a", MessageType::NBirth, birth(0, {"p", "q"}), actions);
    send("a", MessageType::NData, data(1, {{0, 30}}), actions);
    send("b", MessageType::NData, data(2, {{0, 200}}), actions);
    out = ready();
    ASSERT_FALSE(out.empty());
    EXPECT_EQ(out[0].t_ns, 30);
    EXPECT_TRUE(out[0].quality.is_good());
}

TEST_F(GroupStateTest, BadPayloadsUnknownAliasesAndWrongTypesAreCountedAndSkipped) {
    make(SparkplugBusConfig::TimeBase::Wall);
    const std::string junk = "\x0a\xff\xff";
    state->on_message("spBv1.0/g/NDATA/a",
                      {reinterpret_cast<const std::uint8_t*>(junk.data()), junk.size()}, kWall,
                      actions);
    EXPECT_EQ(state->stats().bad_payloads, 1u);
    ASSERT_EQ(actions.log.size(), 1u);
    EXPECT_NE(actions.log[0].find("spBv1.0/g/NDATA/a"), std::string::npos);
    Payload p{.seq = 1};
    p.metrics.push_back({.alias = 42, .t_ns = 5, .value = 1.0});                // unknown alias
    p.metrics.push_back({.alias = 0, .t_ns = 5, .value = std::string("hot")});  // not a Double
    p.metrics.push_back({.alias = 1,
                         .t_ns = 5,
                         .datatype = DataType::Int32,
                         .value = std::uint32_t{3}});  // not what the birth said
    p.metrics.push_back({.alias = 1, .t_ns = 6, .value = 7.0});
    send("a", MessageType::NData, p, actions);
    EXPECT_EQ(state->stats().unknown_aliases, 1u);
    EXPECT_EQ(state->stats().wrong_datatypes, 2u);
    // The first of each kind is named; more are only counted.
    ASSERT_EQ(actions.log.size(), 3u);
    EXPECT_NE(actions.log[1].find("node 'a': NDATA names a metric (alias 42) its birth did not"),
              std::string::npos)
        << actions.log[1];
    EXPECT_NE(actions.log[2].find("node 'a': a value that is not the Double its birth said"),
              std::string::npos)
        << actions.log[2];
    const auto out = ready();
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].value, 7.0);
}

TEST_F(GroupStateTest, LiveSamplesSentAgainAreDroppedByTime) {
    make(SparkplugBusConfig::TimeBase::Wall);
    send("a", MessageType::NData, data(1, {{0, 10}, {0, 20}}), actions);
    send("a", MessageType::NData, data(2, {{0, 20}, {0, 30}}), actions);
    const auto out = ready();
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out[2].t_ns, 30);
    EXPECT_EQ(state->stats().duplicates, 1u);
}

// Historical data (store and forward) goes on marked, older or not, and at once (not
// held for the data time order): the engine puts it into the past and leaves out the
// times it holds.
TEST_F(GroupStateTest, HistoricalSamplesGoOnMarkedAndMoveNoNewestTime) {
    {
        make(SparkplugBusConfig::TimeBase::Data, {"a"});
        send("a", MessageType::NData, data(1, {{0, 10}, {0, 40}}), actions);
        Payload late = data(2, {{0, 10}, {0, 20}, {0, 30}, {0, 50}});
        for (auto& m : late.metrics) m.is_historical = true;
        send("a", MessageType::NData, late, actions);
        send("a", MessageType::NData, data(3, {{0, 45}}), actions);
        std::vector<Sample> out = ready();
        std::vector<Sample> historical;
        for (const Sample& s : out)
            if (models::is_late(s)) historical.push_back(s);
        ASSERT_EQ(historical.size(), 4u);
        EXPECT_EQ(historical[0].t_ns, 10);
        EXPECT_EQ(historical[3].t_ns, 50);
        // 45 is live and newer than the live 40: not a duplicate, whatever came late.
        EXPECT_EQ(state->stats().duplicates, 0u);
        EXPECT_EQ(state->stats().historical, 4u);
        EXPECT_TRUE(std::any_of(out.begin(), out.end(), [](const Sample& s) {
            return s.t_ns == 45 && !models::is_late(s);
        }));
    }
}

TEST_F(GroupStateTest, DeathOfAnOlderSessionIsIgnored) {
    make(SparkplugBusConfig::TimeBase::Wall);
    send("a", MessageType::NData, data(1, {{0, 10}}), actions);
    send("a", MessageType::NDeath,
         Payload{.metrics = {{.name = "bdSeq", .value = std::uint64_t{7}}}}, actions);
    EXPECT_EQ(state->stats().stale_deaths, 1u);
    EXPECT_EQ(state->stats().nodes_online, 2u);
}

TEST_F(GroupStateTest, LostBrokerMakesEveryOnlineNodeBadAndReconnectAsksForBirths) {
    make(SparkplugBusConfig::TimeBase::Wall);
    send("a", MessageType::NData, data(1, {{0, 10}}), actions);
    ready();
    state->on_connection_lost(kWall + 5, actions);
    const auto out = ready();
    ASSERT_EQ(out.size(), 2u);  // a's two signals; b never sent data: nothing to mark
    for (const Sample& s : out) {
        EXPECT_EQ(s.quality, Quality::bad(QualityReason::NoCommunication));
        EXPECT_EQ(s.t_ns, kWall + 5);  // live: the moment of the loss
        EXPECT_TRUE(std::isnan(s.value));
    }
    EXPECT_EQ(state->stats().nodes_online, 0u);
    GroupActions again;
    state->on_connected(again);
    EXPECT_EQ(again.rebirth, (std::vector<std::string>{"a", "b"}));
}

TEST_F(GroupStateTest, DataOfANodeWithoutBirthAsksForOne) {
    make(SparkplugBusConfig::TimeBase::Wall);
    state->on_connection_lost(kWall, actions);
    GroupActions after;
    send("a", MessageType::NData, data(5, {{0, 10}}), after);
    EXPECT_EQ(after.rebirth, std::vector<std::string>{"a"});
    EXPECT_TRUE(ready().empty());
}

}  // namespace
}  // namespace fovea::adapters::sparkplug
