// The sample log both ways: the writer's rows, the format's fields read back exactly,
// and what the writer wrote replayed by SampleLogSource as the same samples.
#include "adapters/replay/sample_log_format.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "adapters/replay/sample_log_source.h"
#include "adapters/replay/sample_log_writer.h"
#include "models/late_sample.h"
#include "tests/support/files.h"

namespace fovea::adapters::replay {
namespace {

std::string seconds(std::int64_t ns) {
    fmt::memory_buffer b;
    append_seconds(b, ns);
    return fmt::to_string(b);
}

TEST(SampleLog, TimesAreSecondsWithMicroseconds) {
    EXPECT_EQ(seconds(0), "0.000000");
    EXPECT_EQ(seconds(1'234'567'890), "1.234568");
    EXPECT_EQ(seconds(1'765'000'000'123'456'000), "1765000000.123456");
    EXPECT_EQ(seconds(-1'000), "-0.000001");
    EXPECT_EQ(seconds(-1'500'000'000), "-1.500000");
}

TEST(SampleLog, WritesRowsWithShortestRoundTripValues) {
    models::SignalRegistry reg;
    (void)reg.add({.name = "v", .unit = "km/h"});
    (void)reg.add({.name = "odd,name", .unit = "\"q\""});
    char* text = nullptr;
    std::size_t size = 0;
    std::FILE* f = open_memstream(&text, &size);
    {
        SampleLogWriter w(reg, f);
        const std::vector<models::Sample> s{
            {1'000'000, 0.1, 0, {}},
            {2'000'000, 1e300, 1, models::Quality::bad(models::QualityReason::SensorFailure)}};
        w.write(s);
        EXPECT_TRUE(w.flush());
        EXPECT_EQ(w.rows(), 2u);
    }
    std::fclose(f);
    EXPECT_EQ(std::string(text, size),
              "time,signal,value,unit,quality\n"
              "0.001000,v,0.1,km/h,good\n"
              "0.002000,\"odd,name\",1e+300,\"\"\"q\"\"\",bad/sensor_failure\n");
    std::free(text);
}

TEST(SampleLog, FieldsReadBackAsTheyWereWritten) {
    for (std::int64_t ns : {0LL, 1'000LL, -1'000LL, 1'765'000'000'123'456'000LL, -1'500'000'000LL})
        EXPECT_EQ(parse_seconds(seconds(ns)), ns) << seconds(ns);
    EXPECT_EQ(parse_seconds("1.000000001"), 1'000'000'001);
    EXPECT_EQ(parse_seconds("12"), 12'000'000'000);
    for (const char* bad : {"", ".5", "1.0000000001", "1,5", "x", "1.2.3"})
        EXPECT_FALSE(parse_seconds(bad)) << bad;

    using models::Quality;
    using models::QualityReason;
    for (Quality q :
         {Quality::good(), Quality::uncertain(QualityReason::Stale),
          Quality::bad(QualityReason::DeviceFailure), Quality::bad(QualityReason::NoCommunication),
          Quality::bad(QualityReason::NotAvailable)})
        EXPECT_EQ(parse_quality(models::format_quality(q)), q) << models::format_quality(q);
    EXPECT_FALSE(parse_quality("fine"));
    EXPECT_FALSE(parse_quality("bad/unplugged"));

    std::vector<std::string> fields;
    std::vector<int> columns;
    ASSERT_TRUE(split_csv("1.0,\"odd,name\",2,\"\"\"q\"\"\",good", fields, columns));
    EXPECT_EQ(fields, (std::vector<std::string>{"1.0", "odd,name", "2", "\"q\"", "good"}));
    EXPECT_EQ(columns, (std::vector<int>{1, 5, 16, 18, 26}));
    EXPECT_FALSE(split_csv("1.0,\"open", fields, columns));
}

struct CollectingSink final : models::SampleSink {
    std::size_t offer(std::span<const models::Sample> s) override { return push(s) ? s.size() : 0; }
    bool push(std::span<const models::Sample> s) override {
        std::lock_guard lock(mutex);
        for (const auto& x : s)
            if (x.signal != models::kDataTimeMark) got.push_back(x);
        return true;
    }
    std::mutex mutex;
    std::vector<models::Sample> got;
};

class SampleLogFile : public ::testing::Test {
  protected:
    void SetUp() override {
        (void)registry.add({.name = "speed", .unit = "km/h"});
        (void)registry.add({.name = "a,b", .unit = "\"bar\""});
    }
    std::vector<models::Sample> replay() {
        SampleLogSource source({.files = {path}}, registry);
        CollectingSink sink;
        source.start(sink);
        for (int i = 0; i < 2000 && !source.finished(); ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        source.stop();
        status = source.status();
        diagnostics = source.diagnostics();
        return sink.got;
    }

    const fovea::testing::TempDir dir{"sample_log"};
    const std::filesystem::path path = dir / "samples.csv";
    models::SignalRegistry registry;
    SourceStatus status;
    models::Diagnostics diagnostics;
};

TEST_F(SampleLogFile, WhatTheWriterWritesReplaysAsTheSameSamples) {
    using models::Quality;
    const std::vector<models::Sample> written{
        {-2'000'000, -0.0, 0, Quality::good()},
        {1'000'000, 0.1, 1, Quality::uncertain(models::QualityReason::Stale)},
        {1'500'000, 1e300, 0, Quality::bad(models::QualityReason::SensorFailure)},
        {2'000'000, 123456.789, 1, Quality::good()},
    };
    {
        std::FILE* f = std::fopen(path.c_str(), "wb");
        ASSERT_NE(f, nullptr);
        SampleLogWriter w(registry, f);
        w.write(written);
        EXPECT_TRUE(w.flush());
        std::fclose(f);
    }
    const auto read = replay();
    EXPECT_TRUE(diagnostics.empty()) << diagnostics.str();
    ASSERT_EQ(read.size(), written.size());
    for (std::size_t i = 0; i < read.size(); ++i) {
        EXPECT_EQ(read[i].t_ns, written[i].t_ns) << i;
        EXPECT_EQ(read[i].value, written[i].value) << i;
        EXPECT_EQ(read[i].signal, written[i].signal) << i;
        EXPECT_EQ(read[i].quality, written[i].quality) << i;
    }
    EXPECT_EQ(status.frames, 4u);
    EXPECT_EQ(status.samples, 4u);
    EXPECT_EQ(status.errors, 0u);
    EXPECT_EQ(status.state, LinkState::Finished);
}

// In a log without the arrival field, a row older than its signal's previous row arrived
// late in the recorded session (the writer writes in arrival order): it is replayed late
// again, right after the row it arrived after (here the "a,b" row of 2 s).
TEST_F(SampleLogFile, ARowOlderThanItsSignalsPreviousRowIsReplayedLate) {
    std::ofstream(path) << "time,signal,value,unit,quality\n"
                           "1.0,speed,1,km/h,good\n"
                           "3.0,speed,3,km/h,good\n"
                           "2.0,\"a,b\",2,\"bar\",good\n"
                           "2.0,speed,2,km/h,good\n"
                           "4.0,speed,4,km/h,good\n";
    const auto read = replay();
    ASSERT_EQ(read.size(), 5u);
    std::vector<std::pair<std::int64_t, bool>> got;
    for (const auto& s : read) got.emplace_back(s.t_ns / 1'000'000'000, models::is_late(s));
    EXPECT_EQ(got, (std::vector<std::pair<std::int64_t, bool>>{
                       {1, false}, {2, false}, {2, true}, {3, false}, {4, false}}));
    EXPECT_EQ(models::without_late_bit(read[2]).signal, 0u);
}

TEST(SampleLog, TheArrivalFieldSaysLateOnTheSamplesThatArrivedLate) {
    models::SignalRegistry reg;
    (void)reg.add({.name = "v", .unit = "km/h"});
    char* text = nullptr;
    std::size_t size = 0;
    std::FILE* f = open_memstream(&text, &size);
    {
        SampleLogWriter w(reg, f, ArrivalColumn::With);
        const std::vector<models::Sample> live{{3'000'000, 3, 0, {}}};
        const std::vector<models::Sample> late{{1'000'000, 1, 0, {}}};
        w.write(live);
        w.write_late(late);
        EXPECT_TRUE(w.flush());
        EXPECT_EQ(w.rows(), 2u);
    }
    std::fclose(f);
    EXPECT_EQ(std::string(text, size),
              "time,signal,value,unit,quality,arrival\n"
              "0.003000,v,3,km/h,good,\n"
              "0.001000,v,1,km/h,good,late\n");
    std::free(text);
}

// With the arrival field, "late" decides (also on a row newer than its signal's others:
// a backlog that came before the live data resumed), and a late row goes where it
// arrived, after the row before it, not to its own time: the engine and the late-data
// journal get it among the live rows they got it among in the recorded session.
TEST_F(SampleLogFile, LateRowsAreReplayedLateWhereTheyArrived) {
    std::ofstream(path) << "time,signal,value,unit,quality,arrival\n"
                           "1.0,speed,1,km/h,good,\n"
                           "5.0,speed,5,km/h,good,\n"
                           "2.0,speed,2,km/h,good,late\n"
                           "3.0,speed,3,km/h,good,late\n"
                           "6.0,\"a,b\",6,\"bar\",good,\n"
                           "7.0,\"a,b\",7,\"bar\",good,late\n"
                           "8.0,speed,8,km/h,good,\n";
    const auto read = replay();
    EXPECT_TRUE(diagnostics.empty()) << diagnostics.str();
    std::vector<std::pair<std::int64_t, bool>> got;
    for (const auto& s : read) got.emplace_back(s.t_ns / 1'000'000'000, models::is_late(s));
    EXPECT_EQ(
        got, (std::vector<std::pair<std::int64_t, bool>>{
                 {1, false}, {5, false}, {2, true}, {3, true}, {6, false}, {7, true}, {8, false}}));
    ASSERT_EQ(read.size(), 7u);
    EXPECT_EQ(models::without_late_bit(read[5]).signal, 1u);
}

// A row has its header's fields: five without the arrival field, six with it.
TEST_F(SampleLogFile, ARowWithoutItsHeadersFieldsOrWithAnUnknownArrivalIsLocated) {
    std::ofstream(path) << "time,signal,value,unit,quality,arrival\n"
                           "1.0,speed,1,km/h,good,\n"
                           "2.0,speed,2,km/h,good\n"
                           "3.0,speed,3,km/h,good,soon\n"
                           "4.0,speed,4,km/h,good,late,x\n";
    EXPECT_EQ(replay().size(), 1u);
    EXPECT_EQ(status.errors, 3u);
    const std::string text = diagnostics.str();
    for (const char* expected :
         {":3:1: error: expected 6 comma-separated fields: time,signal,value,unit,quality,arrival",
          ":4:23: error: \"soon\" is not an arrival (\"late\", or empty for a live sample)",
          ":5:1: error: expected 6 comma-separated fields"})
        EXPECT_NE(text.find(path.string() + expected), std::string::npos) << expected << "\n"
                                                                          << text;
    std::ofstream(path) << "time,signal,value,unit,quality\n"
                           "1.0,speed,1,km/h,good,late\n";
    EXPECT_TRUE(replay().empty());
    EXPECT_NE(diagnostics.str().find(
                  ":2:1: error: expected 5 comma-separated fields: time,signal,value,unit,quality"),
              std::string::npos)
        << diagnostics.str();
    std::ofstream(path) << "time,signal,value\n";
    EXPECT_TRUE(replay().empty());
    EXPECT_NE(
        diagnostics.str().find(
            ":1:1: error: not a Fovea sample log: the first line must be "
            "\"time,signal,value,unit,quality\" or \"time,signal,value,unit,quality,arrival\""),
        std::string::npos)
        << diagnostics.str();
}

TEST_F(SampleLogFile, BadRowsAreLocatedAndSkipped) {
    std::ofstream(path) << "time,signal,value,unit,quality\n"
                           "1.0,speed,5,km/h,good\n"
                           "x,speed,5,km/h,good\n"
                           "2.0,speed,5,km/h\n"
                           "3.0,rpm,5,,good\n"
                           "4.0,speed,five,km/h,good\n"
                           "5.0,speed,5,km/h,fine\n";
    const auto read = replay();
    EXPECT_EQ(read.size(), 1u);
    EXPECT_EQ(status.frames, 6u);
    EXPECT_EQ(status.errors, 5u);
    const std::string text = diagnostics.str();
    for (const char* expected :
         {":3:1: error: \"x\" is not a time in seconds",
          ":4:1: error: expected 5 comma-separated fields: time,signal,value,unit,quality",
          ":5:5: error: signal 'rpm' is not in the project",
          ":6:11: error: \"five\" is not a number", ":7:18: error: \"fine\" is not a quality"})
        EXPECT_NE(text.find(path.string() + expected), std::string::npos) << expected << "\n"
                                                                          << text;
    EXPECT_EQ(status.last_error, diagnostics.items().back().str());
}

}  // namespace
}  // namespace fovea::adapters::replay
