// The replay pacer: data time runs at the chosen speed, pauses, fast-forwards to a
// seek target and resumes the pace from there, pauses at a chosen data time.

#include "adapters/replay/pacer.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace fovea::adapters::replay {
namespace {

using namespace std::chrono_literals;
constexpr std::int64_t kSecond = 1'000'000'000;

TEST(ReplayPacer, FullSpeedLetsEverythingThrough) {
    ReplayPacer pacer(ReplayPacer::kFullSpeed);
    for (std::int64_t t = 0; t < 1000 * kSecond; t += kSecond) EXPECT_TRUE(pacer.due(t));
    EXPECT_FALSE(pacer.data_time_now()) << "at full speed data time does not follow the wall";
}

TEST(ReplayPacer, PacedSampleWaitsForItsTime) {
    ReplayPacer pacer(100.0);  // 100 data seconds per wall second
    EXPECT_TRUE(pacer.due(50 * kSecond)) << "the first sample anchors the pace";
    EXPECT_FALSE(pacer.due(60 * kSecond)) << "10 data seconds are 100 ms of wall time away";
    const auto start = std::chrono::steady_clock::now();
    std::atomic<bool> stop{false};
    EXPECT_TRUE(pacer.wait_until_due(52 * kSecond, stop));
    const auto waited = std::chrono::steady_clock::now() - start;
    EXPECT_GE(waited, 15ms) << "2 data seconds at 100x are 20 ms";
    EXPECT_LT(waited, 2s);
    ASSERT_TRUE(pacer.data_time_now());
    EXPECT_GE(*pacer.data_time_now(), 52 * kSecond);
}

TEST(ReplayPacer, PauseHoldsDataTimeAndStopEndsTheWait) {
    ReplayPacer pacer(1000.0);
    ASSERT_TRUE(pacer.due(0));
    pacer.set_paused(true);
    const auto held = pacer.data_time_now();
    ASSERT_TRUE(held);
    std::this_thread::sleep_for(20ms);
    EXPECT_EQ(pacer.data_time_now(), held) << "paused: data time stands still";
    EXPECT_FALSE(pacer.due(*held + 1));
    std::atomic<bool> stop{false};
    std::thread stopper([&] {
        std::this_thread::sleep_for(30ms);
        stop = true;
        pacer.interrupt();
    });
    EXPECT_FALSE(pacer.wait_until_due(*held + 1, stop)) << "a stop ends the wait";
    stopper.join();
    pacer.set_paused(false);
    std::this_thread::sleep_for(5ms);
    EXPECT_TRUE(pacer.due(*held + 1)) << "resumed from where it stood";
}

TEST(ReplayPacer, FastForwardRushesToTheTargetThenResumesThePaceFromIt) {
    ReplayPacer pacer(1.0);
    ASSERT_TRUE(pacer.due(0));
    pacer.fast_forward_to(100 * kSecond);
    for (std::int64_t t = kSecond; t < 100 * kSecond; t += kSecond) ASSERT_TRUE(pacer.due(t)) << t;
    // At the target the pace starts again from the target: one data second later is one
    // wall second away, not due yet.
    EXPECT_FALSE(pacer.due(101 * kSecond));
    ASSERT_TRUE(pacer.data_time_now());
    EXPECT_GE(*pacer.data_time_now(), 100 * kSecond);
    EXPECT_LT(*pacer.data_time_now(), 101 * kSecond);
}

TEST(ReplayPacer, FastForwardWhilePausedStaysPausedAtTheTarget) {
    ReplayPacer pacer(1.0);
    ASSERT_TRUE(pacer.due(0));
    pacer.set_paused(true);
    pacer.fast_forward_to(10 * kSecond);
    EXPECT_TRUE(pacer.due(9 * kSecond));
    EXPECT_TRUE(pacer.due(10 * kSecond)) << "the target itself is part of the jump";
    EXPECT_FALSE(pacer.due(10 * kSecond + 1));
    EXPECT_TRUE(pacer.paused());
    EXPECT_EQ(pacer.data_time_now(), 10 * kSecond);
}

TEST(ReplayPacer, PauseAtDeliversUpToTheTimeThenPauses) {
    ReplayPacer pacer(ReplayPacer::kFullSpeed);
    pacer.pause_at(5 * kSecond);
    for (std::int64_t t = 0; t <= 5 * kSecond; t += kSecond) ASSERT_TRUE(pacer.due(t)) << t;
    EXPECT_FALSE(pacer.due(6 * kSecond));
    EXPECT_TRUE(pacer.paused());
    EXPECT_EQ(pacer.data_time_now(), 5 * kSecond) << "paused at full speed: data time is known";
    pacer.set_paused(false);
    EXPECT_TRUE(pacer.due(6 * kSecond)) << "resumed at full speed";
}

TEST(ReplayPacer, AWaitWhilePausedTellsHowFarTheReplayGotOnce) {
    // Paused at 5 s with the next sample at 8 s: the source hears 5 s (nothing up to it
    // follows), once however long it waits; with the next sample at 5 s + 1 ns only up to
    // 5 s again, never the next sample's own time.
    ReplayPacer pacer(ReplayPacer::kFullSpeed);
    pacer.pause_at(5 * kSecond);
    ASSERT_TRUE(pacer.due(5 * kSecond));
    ASSERT_FALSE(pacer.due(8 * kSecond));
    std::atomic<bool> stop{false};
    std::vector<std::int64_t> heard;
    std::thread waiter([&] {
        pacer.wait_until_due(8 * kSecond, stop, [&](std::int64_t t) { heard.push_back(t); });
    });
    std::this_thread::sleep_for(70ms);  // several of the wait's 20 ms rounds
    stop = true;
    pacer.interrupt();
    waiter.join();
    EXPECT_EQ(heard, std::vector<std::int64_t>{5 * kSecond});
    heard.clear();
    stop = false;
    EXPECT_FALSE(pacer.due(5 * kSecond + 1));
    std::thread again([&] {
        pacer.wait_until_due(5 * kSecond + 1, stop, [&](std::int64_t t) { heard.push_back(t); });
    });
    std::this_thread::sleep_for(30ms);
    stop = true;
    pacer.interrupt();
    again.join();
    EXPECT_EQ(heard, std::vector<std::int64_t>{5 * kSecond});
}

TEST(ReplayPacer, PauseAtAnOffsetCountsFromTheFirstSample) {
    ReplayPacer pacer(ReplayPacer::kFullSpeed);
    pacer.pause_at_offset(5 * kSecond);
    const std::int64_t epoch = 1'700'000'000 * kSecond;  // a candump log of real time
    ASSERT_TRUE(pacer.due(epoch));
    EXPECT_EQ(pacer.start(), epoch);
    EXPECT_TRUE(pacer.due(epoch + 5 * kSecond));
    EXPECT_FALSE(pacer.due(epoch + 5 * kSecond + 1));
    EXPECT_EQ(pacer.data_time_now(), epoch + 5 * kSecond);
}

TEST(ReplayPacer, FastForwardToAnOffsetCountsFromTheFirstSample) {
    // `fovea replay --from 100s` at speed 1: the first 100 s of the log go out at once,
    // what follows at the pace, from the target on (not rushing to catch up).
    ReplayPacer pacer(1.0);
    pacer.fast_forward_to_offset(100 * kSecond);
    const std::int64_t epoch = 1'700'000'000 * kSecond;
    for (std::int64_t t = 0; t <= 100 * kSecond; t += 10 * kSecond)
        ASSERT_TRUE(pacer.due(epoch + t)) << t;
    EXPECT_FALSE(pacer.due(epoch + 105 * kSecond)) << "5 s after the target: at the pace";
    EXPECT_FALSE(pacer.paused());
}

TEST(ReplayPacer, SpeedChangeKeepsDataTimeContinuous) {
    ReplayPacer pacer(10.0);
    ASSERT_TRUE(pacer.due(0));
    std::this_thread::sleep_for(20ms);
    const auto before = *pacer.data_time_now();
    pacer.set_speed(0.1);
    const auto after = *pacer.data_time_now();
    EXPECT_GE(after, before) << "no jump back";
    EXPECT_LT(after - before, kSecond / 2) << "no jump ahead";
}

}  // namespace
}  // namespace fovea::adapters::replay
