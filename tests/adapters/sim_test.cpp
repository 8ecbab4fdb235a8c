#include "adapters/sim/demo_vehicle.h"

#include <gtest/gtest.h>

#include <map>
#include <numeric>

#include "adapters/sim/sim_source.h"

namespace fovea::adapters::sim {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

std::size_t index_of(std::string_view name) {
    const auto all = demo_signals();
    for (std::size_t i = 0; i < all.size(); ++i)
        if (all[i].name == name) return i;
    ADD_FAILURE() << "no signal " << name;
    return 0;
}

std::vector<models::SignalId> identity_ids() {
    std::vector<models::SignalId> ids(demo_signals().size());
    std::iota(ids.begin(), ids.end(), 0u);
    return ids;
}

std::vector<models::Sample> run(std::int64_t until, std::int64_t chunk, std::uint64_t seed = 1) {
    DemoVehicle v(identity_ids(), seed);
    std::vector<models::Sample> out;
    for (std::int64_t t = chunk; t < until; t += chunk) v.generate(t, out);
    v.generate(until, out);
    return out;
}

TEST(DemoVehicle, HasAboutFortySignalsWithUniqueNames) {
    std::map<std::string_view, int> names;
    for (const auto& s : demo_signals()) {
        EXPECT_GT(s.period_ns, 0) << s.name;
        EXPECT_LT(s.min, s.max) << s.name;
        ++names[s.name];
    }
    EXPECT_GE(names.size(), 40u);
    EXPECT_EQ(names.size(), demo_signals().size());
}

TEST(DemoVehicle, IsDeterministicWhateverTheChunking) {
    const auto a = run(20 * kS, kS / 10);
    const auto b = run(20 * kS, 7 * kS / 3);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].t_ns, b[i].t_ns);
        EXPECT_EQ(a[i].signal, b[i].signal);
        EXPECT_EQ(a[i].value, b[i].value);
    }
    EXPECT_NE(run(2 * kS, kS, 2)[5].value, run(2 * kS, kS, 1)[5].value);  // the seed matters
}

TEST(DemoVehicle, RespectsPeriodsOrderAndRanges) {
    const auto out = run(60 * kS, kS);
    std::map<models::SignalId, std::int64_t> last;
    for (std::size_t i = 0; i < out.size(); ++i) {
        const auto& s = out[i];
        const auto& info = demo_signals()[s.signal];
        if (i > 0) {
            EXPECT_LE(out[i - 1].t_ns, s.t_ns);
        }
        EXPECT_GE(s.value, info.min) << info.name;
        EXPECT_LE(s.value, info.max) << info.name;
        if (last.contains(s.signal)) {
            EXPECT_EQ(s.t_ns - last[s.signal], info.period_ns) << info.name;
        }
        last[s.signal] = s.t_ns;
    }
    // 60 s of engine_speed at 10 ms.
    EXPECT_EQ(std::count_if(out.begin(), out.end(), [](auto& s) { return s.signal == 0; }), 6000);
}

TEST(DemoVehicle, ScenarioOverheatsBetweenSixtyAndOneHundredSeconds) {
    const auto coolant = index_of("coolant_temp");
    EXPECT_LT(DemoVehicle::clean_value(coolant, 59.0), 92.0);
    EXPECT_GT(DemoVehicle::clean_value(coolant, 85.0), 105.0);
    EXPECT_GT(DemoVehicle::clean_value(coolant, 110.0), 115.0);
    EXPECT_LT(DemoVehicle::clean_value(coolant, 180.0), 92.0);
}

TEST(DemoVehicle, ScenarioDriftsOneWheelFromNinetySeconds) {
    const auto fl = index_of("wheel_speed_fl"), rr = index_of("wheel_speed_rr");
    EXPECT_NEAR(DemoVehicle::clean_value(rr, 85.0), DemoVehicle::clean_value(fl, 85.0), 1.0);
    EXPECT_GT(DemoVehicle::clean_value(rr, 110.0) - DemoVehicle::clean_value(fl, 110.0), 10.0);
    EXPECT_NEAR(DemoVehicle::clean_value(rr, 165.0), DemoVehicle::clean_value(fl, 165.0), 1.0);
}

TEST(DemoVehicle, ScenarioSilencesOilPressureFromOneHundredTwentySeconds) {
    const auto oil = index_of("oil_pressure");
    const auto out = run(170 * kS, kS);
    std::int64_t gap_start = 0, gap_end = 0, previous = -1;
    for (const auto& s : out) {
        if (s.signal != oil) continue;
        if (previous >= 0 && s.t_ns - previous > kS) gap_start = previous, gap_end = s.t_ns;
        previous = s.t_ns;
    }
    EXPECT_NEAR(static_cast<double>(gap_start) / kS, 120.0, 0.06);
    EXPECT_NEAR(static_cast<double>(gap_end) / kS, 150.0, 0.06);
}

TEST(DemoVehicle, ScenarioDeflatesRearLeftTyreInTheFirstMinute) {
    const auto rl = index_of("tyre_pressure_rl");
    EXPECT_GT(DemoVehicle::clean_value(rl, 10.0), 225.0);
    EXPECT_LT(DemoVehicle::clean_value(rl, 60.0), 200.0);
    EXPECT_GT(DemoVehicle::clean_value(rl, 190.0), 225.0);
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

TEST(SimSource, FullSpeedDeliversTheWholeScenarioAndFinishes) {
    SimConfig c;
    c.ids = identity_ids();
    c.speed = 0;
    c.duration_ns = 30 * kS;
    SimSource source(c);
    CountingSink sink;
    source.start(sink);
    for (int i = 0; i < 500 && !source.finished(); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    source.stop();
    EXPECT_TRUE(source.finished());
    EXPECT_EQ(sink.got.size(), run(30 * kS, kS).size());
    EXPECT_EQ(source.status().samples, sink.got.size());
    EXPECT_EQ(source.status().state, LinkState::Finished);
}

}  // namespace
}  // namespace fovea::adapters::sim
