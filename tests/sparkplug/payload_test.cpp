// The Sparkplug B codec, topics, broker URLs and STATE messages.
#include "adapters/sparkplug/payload.h"

#include <gtest/gtest.h>

#include <cmath>

#include "adapters/sparkplug/connection.h"
#include "adapters/sparkplug/host_state.h"
#include "adapters/sparkplug/topic.h"

namespace fovea::adapters::sparkplug {
namespace {

using models::Quality;
using models::QualityReason;

std::span<const std::uint8_t> bytes_of(const std::string& s) {
    return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

TEST(SparkplugPayload, BirthMetricKeepsItsPropertiesThroughTheWire) {
    Payload birth{.t_ns = 1'700'000'000'000'000'000, .seq = 0};
    birth.metrics.push_back({.name = "coolant_temp",
                             .alias = 7,
                             .t_ns = 1'700'000'000'123'456'789,
                             .datatype = DataType::Double,
                             .value = 88.5,
                             .unit = "degC",
                             .low = -40.0,
                             .high = 150.0,
                             .period_ns = 100'000'000,
                             .description = "engine coolant"});
    const auto decoded = decode(bytes_of(encode(birth)));
    ASSERT_TRUE(decoded) << decoded.error();
    EXPECT_EQ(*decoded, birth);
}

TEST(SparkplugPayload, SubMillisecondTimesAndQualityCrossTheWireExactly) {
    Payload data{.seq = 5};
    data.metrics.push_back({.alias = 1, .t_ns = 1'000'001, .value = 1.0});
    data.metrics.push_back({.alias = 2,
                            .t_ns = 2'000'000,
                            .value = std::nan(""),
                            .is_historical = true,
                            .quality = Quality::bad(QualityReason::NoCommunication)});
    const auto decoded = decode(bytes_of(encode(data)));
    ASSERT_TRUE(decoded);
    ASSERT_EQ(decoded->metrics.size(), 2u);
    EXPECT_EQ(decoded->metrics[0].t_ns, 1'000'001);
    EXPECT_EQ(decoded->metrics[1].t_ns, 2'000'000);
    EXPECT_TRUE(decoded->metrics[1].is_historical);
    EXPECT_EQ(decoded->metrics[1].quality, Quality::bad(QualityReason::NoCommunication));
    EXPECT_TRUE(std::isnan(std::get<double>(decoded->metrics[1].value)));
    EXPECT_EQ(decoded->seq, 5u);
}

TEST(SparkplugPayload, TruncatedPayloadIsAnErrorNotACrash) {
    Payload p{.seq = 1};
    p.metrics.push_back({.name = "a long metric name", .alias = 3, .value = 2.0});
    const std::string wire = encode(p);
    for (std::size_t n = 1; n < wire.size(); ++n) {
        const std::string cut = wire.substr(0, n);
        const auto decoded = decode(bytes_of(cut));
        if (!decoded) {
            EXPECT_NE(decoded.error().find("not a Sparkplug B payload"), std::string::npos);
        }
    }
    EXPECT_FALSE(decode(bytes_of(wire.substr(0, wire.size() - 1))));
}

TEST(SparkplugPayload, SignedIntegersAreTwosComplementInTheUnsignedFields) {
    EXPECT_EQ(numeric_value(WireValue{std::uint32_t{0xFFFFFFFF}}, DataType::Int32), -1.0);
    EXPECT_EQ(numeric_value(WireValue{std::uint32_t{0xFFFFFFFF}}, DataType::UInt32), 4294967295.0);
    EXPECT_EQ(numeric_value(WireValue{~std::uint64_t{0}}, DataType::Int64), -1.0);
    EXPECT_EQ(numeric_value(WireValue{true}, DataType::Boolean), 1.0);
    EXPECT_EQ(numeric_value(WireValue{2.5f}, DataType::Float), 2.5);
    // A member that does not fit the type is no number.
    EXPECT_FALSE(numeric_value(WireValue{std::string("12")}, DataType::Double));
    EXPECT_FALSE(numeric_value(WireValue{1.0}, DataType::Int32));
    EXPECT_FALSE(numeric_value(WireValue{1.0}, DataType::String));
}

TEST(SparkplugPayload, OpcQualityCodesRoundTripEveryReasonTheyCanSay) {
    for (const Quality q :
         {Quality::good(), Quality::uncertain(QualityReason::LastUsable),
          Quality::uncertain(QualityReason::EngineeringUnitsExceeded),
          Quality::uncertain(QualityReason::Transient),
          Quality::bad(QualityReason::NoCommunication), Quality::bad(QualityReason::SensorFailure),
          Quality::bad(QualityReason::ConfigurationError),
          Quality::bad(QualityReason::DeviceFailure), Quality::bad(QualityReason::NotAvailable)})
        EXPECT_EQ(from_opc_quality(opc_quality(q)), q) << models::format_quality(q);
    EXPECT_EQ(opc_quality(Quality::good()), 192);
    EXPECT_EQ(from_opc_quality(0x08),
              Quality::bad(QualityReason::NoCommunication));  // not connected
}

TEST(SparkplugTopic, ParsesNodeAndDeviceTopicsAndRefusesOthers) {
    const auto t = parse_topic("spBv1.0/plant/NDATA/line1");
    ASSERT_TRUE(t);
    EXPECT_EQ(t->group, "plant");
    EXPECT_EQ(t->type, MessageType::NData);
    EXPECT_EQ(t->node, "line1");
    const auto d = parse_topic("spBv1.0/plant/DDATA/line1/pump");
    ASSERT_TRUE(d);
    EXPECT_EQ(d->device, "pump");
    EXPECT_FALSE(parse_topic("spBv1.0/STATE/host"));
    EXPECT_FALSE(parse_topic("spBv1.0/plant/NDATA"));
    EXPECT_FALSE(parse_topic("spBv1.0/plant/NDATA/line1/extra"));
    EXPECT_FALSE(parse_topic("spAv1.0/plant/NDATA/line1"));
    EXPECT_FALSE(parse_topic("spBv1.0/plant/NSTUFF/line1"));
    EXPECT_EQ(node_topic("plant", MessageType::NBirth, "line1"), "spBv1.0/plant/NBIRTH/line1");
    EXPECT_FALSE(valid_id("a/b"));
    EXPECT_FALSE(valid_id("+"));
    EXPECT_FALSE(valid_id(""));
}

TEST(SparkplugConnection, BrokerUrlsNameTlsHostAndPort) {
    auto plain = parse_broker_url("mqtt://127.0.0.1:1884");
    ASSERT_TRUE(plain);
    EXPECT_EQ(*plain, (BrokerAddress{false, "127.0.0.1", 1884}));
    auto tls = parse_broker_url("mqtts://broker.local");
    ASSERT_TRUE(tls);
    EXPECT_EQ(*tls, (BrokerAddress{true, "broker.local", 8883}));
    EXPECT_FALSE(parse_broker_url("tcp://x:1"));
    EXPECT_FALSE(parse_broker_url("mqtt://x:0"));
    EXPECT_FALSE(parse_broker_url("mqtt://x:port"));
    EXPECT_FALSE(parse_broker_url("mqtt://:1883"));
}

TEST(SparkplugState, OnlineAndOfflineAsJson) {
    EXPECT_EQ(parse_state_online(state_payload(true, 5'000'000)), true);
    EXPECT_EQ(parse_state_online(state_payload(false, 5'000'000)), false);
    EXPECT_EQ(state_payload(true, 5'000'000), R"({"online":true,"timestamp":5})");
    EXPECT_FALSE(parse_state_online("OFFLINE"));
    EXPECT_FALSE(parse_state_online(R"({"online":"yes"})"));
    EXPECT_EQ(state_topic("ctl"), "spBv1.0/STATE/ctl");
}

}  // namespace
}  // namespace fovea::adapters::sparkplug
