// One writer, three readers, a small ring that wraps thousands of times while they
// read: every window a reader gets must be exactly what was pushed, contiguous and in
// order. Built with ThreadSanitizer by `make test`, which also proves the ring has no
// data race.

#include "models/ring.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <random>
#include <thread>

#include "models/sample.h"

namespace fovea::models {
namespace {

constexpr std::int64_t kStep = 10;
Sample nth(std::uint64_t i) {
    return {static_cast<std::int64_t>(i) * kStep, static_cast<double>(i),
            static_cast<SignalId>(i % 7), Quality::good()};
}

bool is_nth(const Sample& s, std::uint64_t i) {
    const Sample e = nth(i);
    return s.t_ns == e.t_ns && s.value == e.value && s.signal == e.signal && s.quality == e.quality;
}

TEST(RingConcurrency, OneWriterThreeReadersSeeConsistentWindows) {
    constexpr std::uint64_t kPushes = 400'000;
    Ring<Sample> ring(256);
    std::atomic<bool> done{false};
    std::atomic<std::uint64_t> bad{0}, windows{0}, truncated{0};

    auto reader = [&](unsigned seed) {
        std::mt19937_64 rng(seed);
        std::vector<Sample> out;
        while (!done.load(std::memory_order_acquire)) {
            const std::uint64_t end = ring.written();
            const std::uint64_t span = 1 + rng() % 300;
            const std::uint64_t first = end > span ? end - span : 0;
            const auto from =
                static_cast<std::int64_t>(first) * kStep + static_cast<std::int64_t>(rng() % kStep);
            const auto to = from + static_cast<std::int64_t>(span) * kStep;
            const auto w = ring.read_window(from, to, out);
            windows.fetch_add(1, std::memory_order_relaxed);
            if (w.truncated) truncated.fetch_add(1, std::memory_order_relaxed);
            for (std::size_t k = 0; k < out.size(); ++k) {
                if (!is_nth(out[k], w.first_index + k) || out[k].t_ns < from || out[k].t_ns > to) {
                    bad.fetch_add(1);
                    break;
                }
            }
            if (!w.truncated && !out.empty() && out.front().t_ns >= from + kStep) bad.fetch_add(1);
            if (auto last = ring.latest();
                last && !is_nth(*last, static_cast<std::uint64_t>(last->value)))
                bad.fetch_add(1);
            std::vector<Sample> by_index;
            const std::uint64_t at = ring.read(first, 64, by_index);
            for (std::size_t k = 0; k < by_index.size(); ++k)
                if (!is_nth(by_index[k], at + k)) {
                    bad.fetch_add(1);
                    break;
                }
        }
    };

    std::thread readers[] = {std::thread(reader, 1u), std::thread(reader, 2u),
                             std::thread(reader, 3u)};
    // Keep writing until the readers have done enough reads against a moving ring
    // (on a fast machine 400k pushes can finish before a reader thread starts).
    std::uint64_t pushed = 0;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (pushed < kPushes ||
           (windows.load() < 3000 && std::chrono::steady_clock::now() < give_up))
        ring.push(nth(pushed++));
    done.store(true, std::memory_order_release);
    for (auto& t : readers) t.join();

    EXPECT_EQ(bad.load(), 0u);
    EXPECT_GE(windows.load(), 3000u);
    EXPECT_EQ(ring.written(), pushed);
    EXPECT_EQ(ring.overwritten(), pushed - ring.capacity());
}

}  // namespace
}  // namespace fovea::models
