#include "adapters/can/log_source.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <limits>
#include <thread>

#include "adapters/can/bus_signals.h"
#include "adapters/can/candump.h"
#include "adapters/sim/demo_can.h"
#include "tests/can/test_util.h"

namespace fovea::adapters::can {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

// Keeps the samples; a paced source's data-time marks (not samples) apart.
struct CountingSink : models::SampleSink {
    std::vector<models::Sample> got;
    std::vector<std::int64_t> marks;
    std::int64_t newest = std::numeric_limits<std::int64_t>::min();  // samples and marks
    bool out_of_order = false;
    std::size_t offer(std::span<const models::Sample> b) override {
        for (const auto& s : b) {
            out_of_order |= s.t_ns < newest;
            newest = std::max(newest, s.t_ns);
            if (s.signal == models::kDataTimeMark)
                marks.push_back(s.t_ns);
            else
                got.push_back(s);
        }
        return b.size();
    }
    bool push(std::span<const models::Sample> b) override {
        offer(b);
        return true;
    }
};

Database demo_db() {
    models::Diagnostics d;
    auto db = sim::load_sim_dbc({}, d);
    EXPECT_TRUE(db);
    return std::move(*db);
}

std::vector<CanFrame> demo_frames(std::int64_t until) {
    std::vector<models::SignalId> ids(sim::demo_signals().size());
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<models::SignalId>(i);
    sim::DemoVehicle vehicle(ids, 3);
    std::vector<models::Sample> samples;
    vehicle.generate(until, samples);
    auto link = sim::DemoCanLink::create(demo_db());
    std::vector<CanFrame> frames;
    (*link)->encode(samples, frames);
    return frames;
}

std::string write(const std::vector<CanFrame>& frames, const std::string& name,
                  std::string_view iface, int parity = -1) {
    const std::string path = ::testing::TempDir() + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    CandumpWriter w(f);
    for (std::size_t i = 0; i < frames.size(); ++i)
        if (parity < 0 || static_cast<int>(i % 2) == parity) w.write(frames[i], iface);
    std::fclose(f);
    return path;
}

std::vector<models::Sample> run(LogSourceConfig config) {
    LogSource source(std::move(config));
    CountingSink sink;
    source.start(sink);
    for (int i = 0; i < 2000 && !source.finished(); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    source.stop();
    EXPECT_TRUE(source.finished());
    EXPECT_EQ(source.status().state, LinkState::Finished);
    return sink.got;
}

LogBus demo_bus(std::string iface, models::SignalRegistry& registry) {
    LogBus bus;
    bus.interface = std::move(iface);
    bus.databases = {demo_db()};
    auto ids = register_bus_signals(Decoder(bus.databases, bus.options), "vehicle", registry);
    EXPECT_TRUE(ids);
    bus.ids = *ids;
    return bus;
}

// A replayed log gives the samples decoding its frames gives, named as the registry names them.
TEST(LogSource, ReplaysADemoLogIntoTheSinkWithNothingLost) {
    const auto frames = demo_frames(20 * kS);
    const std::string path = write(frames, "fovea_replay.log", "vcan0");
    models::SignalRegistry registry;
    LogSourceConfig c;
    c.logs = {path};
    c.buses.push_back(demo_bus("vcan0", registry));
    ASSERT_TRUE(registry.find("engine_speed"));  // unique names stay plain
    EXPECT_EQ(registry.info(*registry.find("engine_speed")).expected_period_ns,
              10'000'000);  // GenMsgCycleTime
    const auto got = run(c);
    Decoder reference({demo_db()}, {});
    std::vector<DecodedValue> v(reference.max_signals());
    std::size_t k = 0;
    for (const auto& f : frames) {
        const std::size_t n = reference.decode(f, v);
        for (std::size_t i = 0; i < n; ++i, ++k) {
            ASSERT_LT(k, got.size());
            EXPECT_EQ(got[k].t_ns, f.t_ns / 1000 * 1000);  // candump keeps microseconds
            EXPECT_EQ(got[k].signal, c.buses[0].ids[v[i].signal]);
            EXPECT_EQ(got[k].value, v[i].value);
        }
    }
    EXPECT_EQ(k, got.size());
    std::filesystem::remove(path);
}

TEST(LogSource, MergesLogsInTimeOrderAndCountsUnmappedBuses) {
    const auto frames = demo_frames(5 * kS);
    const std::string even = write(frames, "fovea_even.log", "vcan0", 0);
    const std::string odd = write(frames, "fovea_odd.log", "vcan0", 1);
    const std::string other = write(frames, "fovea_other.log", "can7");
    models::SignalRegistry registry;
    LogSourceConfig c;
    c.logs = {odd, even, other};
    c.buses.push_back(demo_bus("vcan0", registry));
    c.speed = 50;  // paced: 5 s of data in about 0.1 s
    LogSource source(c);
    CountingSink sink;
    source.start(sink);
    for (int i = 0; i < 2000 && !source.finished(); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    source.stop();
    ASSERT_TRUE(source.finished());
    EXPECT_FALSE(sink.out_of_order) << "samples and marks in time order";
    EXPECT_FALSE(sink.marks.empty()) << "waiting for the pace, the source says how far it got";
    EXPECT_EQ(source.status().frames, 2 * frames.size());
    EXPECT_EQ(source.stats().unmapped_frames, frames.size());
    EXPECT_EQ(source.stats().unknown_frames, 0u);
    EXPECT_EQ(source.status().samples, sink.got.size());
    for (const auto& p : {even, odd, other}) std::filesystem::remove(p);
}

TEST(LogSource, ReportsMissingLogsAndMalformedLines) {
    const std::string path = ::testing::TempDir() + "/fovea_bad.log";
    std::FILE* f = std::fopen(path.c_str(), "wb");
    std::fputs("(1.000000) vcan0 100#0000000000000000\n(1.000001) vcan0 10#00\n", f);
    std::fclose(f);
    models::SignalRegistry registry;
    LogSourceConfig c;
    c.logs = {path, "/nonexistent/fovea.log"};
    c.buses.push_back(demo_bus("*", registry));
    LogSource source(c);
    CountingSink sink;
    source.start(sink);
    for (int i = 0; i < 1000 && !source.finished(); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    source.stop();
    EXPECT_EQ(source.status().errors, 1u);
    EXPECT_EQ(sink.got.size(), 1u);  // message 0x100 carries engine_speed
    const auto d = source.diagnostics();
    ASSERT_EQ(d.items().size(), 2u);
    EXPECT_NE(d.str().find("/nonexistent/fovea.log: error: cannot open the log"),
              std::string::npos);
    EXPECT_NE(d.str().find("fovea_bad.log:2:18: error:"), std::string::npos);
    std::filesystem::remove(path);
}

TEST(BusSignals, QualifiesNamesThatRepeat) {
    models::Diagnostics d;
    auto db = load_dbc(test::data_path("dbc/opendbc__test.dbc"), d);
    ASSERT_TRUE(db);
    Decoder decoder({*db}, {});
    models::SignalRegistry registry;
    auto ids = register_bus_signals(decoder, "chassis", registry);
    ASSERT_TRUE(ids);
    EXPECT_TRUE(registry.find("STEERING_CONTROL.COUNTER"));  // COUNTER is in three messages
    EXPECT_TRUE(registry.find("STEER_TORQUE"));
    auto again = register_bus_signals(decoder, "second", registry);  // the same DBC on another bus
    ASSERT_TRUE(again);
    EXPECT_TRUE(registry.find("second.STEERING_CONTROL.STEER_TORQUE"));
}

}  // namespace
}  // namespace fovea::adapters::can
