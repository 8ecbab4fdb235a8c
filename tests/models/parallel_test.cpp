// The one thread pool: every unit runs once, on at most the threads asked for, each
// thread of a loop with its own worker number; threads are started once and reused;
// loops may run from several threads at once and inside each other.
#include "models/parallel.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace fovea::models {
namespace {

TEST(ThreadPool, EveryUnitRunsExactlyOnce) {
    ThreadPool pool;
    for (int threads : {1, 2, 3, 8})
        for (std::size_t count : {0u, 1u, 2u, 7u, 1000u}) {
            std::vector<std::atomic<int>> runs(count);
            pool.run(count, threads, [&](std::size_t u, int) { runs[u].fetch_add(1); });
            for (std::size_t u = 0; u < count; ++u)
                EXPECT_EQ(runs[u].load(), 1)
                    << "unit " << u << " of " << count << ", " << threads << " threads";
        }
}

TEST(ThreadPool, ALoopUsesAtMostTheThreadsAskedForEachWithItsOwnWorkerNumber) {
    ThreadPool pool;
    for (int threads : {1, 2, 4}) {
        std::mutex mutex;
        std::set<std::thread::id> ids;
        std::vector<std::atomic<int>> busy(static_cast<std::size_t>(threads));
        std::atomic<bool> shared_number{false}, out_of_range{false};
        pool.run(400, threads, [&](std::size_t, int worker) {
            if (worker < 0 || worker >= threads) {
                out_of_range = true;
                return;
            }
            if (busy[static_cast<std::size_t>(worker)].fetch_add(1) != 0) shared_number = true;
            {
                std::lock_guard lock(mutex);
                ids.insert(std::this_thread::get_id());
            }
            std::this_thread::sleep_for(std::chrono::microseconds(20));
            busy[static_cast<std::size_t>(worker)].fetch_sub(1);
        });
        EXPECT_FALSE(out_of_range) << threads;
        EXPECT_FALSE(shared_number) << "two threads worked as one worker at once";
        EXPECT_LE(ids.size(), static_cast<std::size_t>(threads));
        EXPECT_TRUE(ids.count(std::this_thread::get_id())) << "the caller works too";
    }
}

TEST(ThreadPool, OneThreadRunsEverythingOnTheCallerInOrder) {
    ThreadPool pool;
    std::vector<std::size_t> order;
    const std::thread::id caller = std::this_thread::get_id();
    pool.run(5, 1, [&](std::size_t u, int worker) {
        EXPECT_EQ(worker, 0);
        EXPECT_EQ(std::this_thread::get_id(), caller);
        order.push_back(u);
    });
    EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
    EXPECT_EQ(pool.workers(), 0) << "a loop of one thread starts none";
}

TEST(ThreadPool, ThreadsAreStartedOnceAndReused) {
    ThreadPool pool;
    EXPECT_EQ(pool.workers(), 0);
    std::atomic<std::size_t> total{0};
    for (int render = 0; render < 200; ++render)
        pool.run(16, 3, [&](std::size_t u, int) { total.fetch_add(u); });
    EXPECT_EQ(total.load(), 200u * (15 * 16 / 2));
    EXPECT_EQ(pool.workers(), 2);
    pool.run(16, 2, [](std::size_t, int) {});
    EXPECT_EQ(pool.workers(), 2) << "a smaller loop starts nothing";
    pool.run(3, 64, [](std::size_t, int) {});
    EXPECT_EQ(pool.workers(), 2) << "never more helpers than units after the first";
}

TEST(ThreadPool, LoopsRunFromSeveralThreadsAtOnce) {
    ThreadPool pool;
    constexpr int kCallers = 4;
    std::vector<std::uint64_t> sums(kCallers);
    std::vector<std::thread> callers;
    for (int c = 0; c < kCallers; ++c)
        callers.emplace_back([&, c] {
            for (int round = 0; round < 50; ++round) {
                std::vector<std::uint64_t> part(100);
                pool.run(part.size(), 3, [&](std::size_t u, int) { part[u] = u * (c + 1); });
                for (std::uint64_t v : part) sums[static_cast<std::size_t>(c)] += v;
            }
        });
    for (auto& t : callers) t.join();
    for (int c = 0; c < kCallers; ++c)
        EXPECT_EQ(sums[static_cast<std::size_t>(c)], 50u * 4950u * static_cast<unsigned>(c + 1));
}

TEST(ThreadPool, ALoopMayRunLoopsInside) {
    ThreadPool pool;
    std::vector<std::atomic<int>> cells(8 * 32);
    pool.run(8, 3, [&](std::size_t row, int) {
        pool.run(32, 3, [&](std::size_t col, int) { cells[row * 32 + col].fetch_add(1); });
    });
    for (const auto& c : cells) EXPECT_EQ(c.load(), 1);
}

TEST(ThreadPool, ParallelForUsesTheSharedPool) {
    EXPECT_EQ(&ThreadPool::shared(), &ThreadPool::shared());
    std::vector<int> squares(50);
    parallel_for(squares.size(), 2,
                 [&](std::size_t u, int) { squares[u] = static_cast<int>(u * u); });
    EXPECT_EQ(squares[49], 49 * 49);
    EXPECT_GE(ThreadPool::shared().workers(), 1);
}

}  // namespace
}  // namespace fovea::models
