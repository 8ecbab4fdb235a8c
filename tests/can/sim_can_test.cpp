#include "adapters/sim/demo_can.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <thread>

#include "adapters/can/encoder.h"
#include "adapters/sim/sim_source.h"
#include "tests/can/test_util.h"

namespace fovea::adapters::sim {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

std::vector<models::SignalId> catalog_ids() {
    std::vector<models::SignalId> ids(demo_signals().size());
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<models::SignalId>(i);
    return ids;
}

std::unique_ptr<DemoCanLink> demo_link() {
    models::Diagnostics d;
    auto db = load_sim_dbc({}, d);
    EXPECT_TRUE(db);
    EXPECT_TRUE(d.items().empty()) << d.str();  // the bundled DBC is clean
    auto link = DemoCanLink::create(std::move(*db));
    EXPECT_TRUE(link);
    return link ? std::move(*link) : nullptr;
}

// cantools' test_encode_decode_no_scaling asserts this encoding of motohawk's message.
TEST(Encoder, WritesMotorolaSignalsAsCantoolsDoes) {
    models::Diagnostics d;
    auto db = can::load_dbc(can::test::data_path("dbc/cantools__motohawk.dbc"), d);
    ASSERT_TRUE(db);
    std::array<std::uint8_t, 64> data{};
    const auto& m = db->messages.at(0);
    EXPECT_TRUE(can::encode_signal(m.signals.at(0), 250.55, data));  // Temperature
    EXPECT_TRUE(can::encode_signal(m.signals.at(1), 3.2, data));     // AverageRadius
    EXPECT_TRUE(can::encode_signal(m.signals.at(2), 1, data));       // Enable
    EXPECT_EQ(data[0], 0xC0);
    EXPECT_EQ(data[1], 0x06);
    EXPECT_EQ(data[2], 0xE0);
    EXPECT_FALSE(can::encode_signal(m.signals.at(1), 99.0, data));  // 6 bits hold at most 6.3
}

// The demo scenario through CAN: the same samples, at the same times, with values that
// differ from the simulator's only by the DBC's quantisation.
TEST(DemoCanLink, RoundTripsTheScenarioThroughTheDemoDbc) {
    auto link = demo_link();
    ASSERT_TRUE(link);
    DemoVehicle vehicle(catalog_ids(), 1);
    std::vector<models::Sample> truth;
    vehicle.generate(200 * kS, truth);
    std::vector<can::CanFrame> frames;
    link->encode(truth, frames);
    std::vector<models::Sample> decoded;
    link->decode(frames, catalog_ids(), decoded);
    ASSERT_EQ(decoded.size(), truth.size());
    EXPECT_EQ(link->clamped(), 0u);
    EXPECT_EQ(link->decoder().stats().unknown, 0u);
    EXPECT_EQ(frames.size(), truth.size());  // one message per sensor
    // Decoded order within one time may differ (message by message); compare by key.
    std::map<std::pair<std::int64_t, models::SignalId>, double> want;
    for (const auto& s : truth) want[{s.t_ns, s.signal}] = s.value;
    const auto& db = link->decoder().databases().front();
    std::map<std::string_view, double> step;
    for (const auto& m : db.messages)
        for (const auto& s : m.signals) step[s.name] = s.factor;
    for (std::size_t i = 0; i < decoded.size(); ++i) {
        const auto& s = decoded[i];
        if (i > 0) {
            ASSERT_LE(decoded[i - 1].t_ns, s.t_ns);
        }
        const auto it = want.find({s.t_ns, s.signal});
        ASSERT_NE(it, want.end());
        const auto name = demo_signals()[s.signal].name;
        EXPECT_LE(std::abs(s.value - it->second), step[name] / 2 + 1e-9)
            << name << " at " << s.t_ns;
    }
}

struct CountingSink : models::SampleSink {
    std::vector<models::Sample> got;
    std::size_t offer(std::span<const models::Sample> b) override {
        got.insert(got.end(), b.begin(), b.end());
        return b.size();
    }
    bool push(std::span<const models::Sample> b) override {
        offer(b);
        return true;
    }
};

TEST(SimSource, DeliversTheDecodedFramesWhenThroughCan) {
    SimConfig c;
    c.ids = catalog_ids();
    c.speed = 0;
    c.duration_ns = 30 * kS;
    c.can = demo_link();
    SimSource source(c);
    CountingSink sink;
    source.start(sink);
    for (int i = 0; i < 1000 && !source.finished(); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    source.stop();
    ASSERT_TRUE(source.finished());
    DemoVehicle vehicle(catalog_ids(), 1);
    std::vector<models::Sample> truth;
    vehicle.generate(30 * kS, truth);
    EXPECT_EQ(sink.got.size(), truth.size());
    EXPECT_GT(source.status().frames, 0u);
    EXPECT_EQ(source.status().frames, truth.size());
}

}  // namespace
}  // namespace fovea::adapters::sim
