// Session::wait_finished(): a headless command waits for its sources without polling.
// It wakes when the last source announces its end or when wake() is called, and
// otherwise sleeps until its deadline.

#include "runtime/session.h"

#include <gtest/gtest.h>

#include <time.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

namespace fovea::runtime {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// Finishes `after` its start, on a thread of its own, and counts how often it is asked.
class FiniteSource final : public adapters::Source {
  public:
    explicit FiniteSource(std::chrono::milliseconds after) : after_(after) {}
    ~FiniteSource() override { stop(); }
    std::string_view name() const override { return "finite"; }
    void start(models::SampleSink&) override {
        thread_ = std::thread([this] {
            std::this_thread::sleep_for(after_);
            finished_.store(true);
            announce_finished();
        });
    }
    void stop() override {
        if (thread_.joinable()) thread_.join();
    }
    adapters::SourceStatus status() const override { return {}; }
    bool finished() const override {
        ++asked;
        return finished_.load();
    }
    mutable std::atomic<int> asked{0};

  private:
    const std::chrono::milliseconds after_;
    std::atomic<bool> finished_{false};
    std::thread thread_;
};

// A live source: it never finishes.
class EndlessSource final : public adapters::Source {
  public:
    std::string_view name() const override { return "endless"; }
    void start(models::SampleSink&) override {}
    void stop() override {}
    adapters::SourceStatus status() const override { return {}; }
    bool finished() const override {
        ++asked;
        return false;
    }
    mutable std::atomic<int> asked{0};
};

std::unique_ptr<Session> empty_session() {
    auto created = Session::create(Project{}, {});
    EXPECT_TRUE(created) << created.error().str();
    return std::move(*created);
}

double thread_cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

TEST(SessionWait, ReturnsWhenTheLastSourceAnnouncesItsEnd) {
    auto session = empty_session();
    session->add_source(std::make_unique<FiniteSource>(50ms));
    session->add_source(std::make_unique<FiniteSource>(200ms));
    session->start();
    const auto start = Clock::now();
    EXPECT_TRUE(session->wait_finished(start + 60s));
    const auto waited = Clock::now() - start;
    EXPECT_TRUE(session->finished());
    EXPECT_GE(waited, 190ms) << "not before the later source finished";
    EXPECT_LT(waited, 200ms + 10s) << "woken by the source, not by the deadline";
    session->stop();
}

TEST(SessionWait, SleepsUntilTheDeadlineInsteadOfPolling) {
    auto session = empty_session();
    auto endless = std::make_unique<EndlessSource>();
    const auto& source = *endless;
    session->add_source(std::move(endless));
    session->start();
    const auto start = Clock::now();
    const double cpu = thread_cpu_seconds();
    EXPECT_FALSE(session->wait_finished(start + 500ms)) << "the deadline came first";
    EXPECT_GE(Clock::now() - start, 500ms);
    // A 20 ms sleep loop would have asked the source 25 times; a condition variable asks
    // once before it sleeps and once when the deadline wakes it.
    EXPECT_LE(source.asked.load(), 4);
    EXPECT_LT(thread_cpu_seconds() - cpu, 0.1) << "waiting must not burn CPU";
    session->stop();
}

TEST(SessionWait, WakeEndsTheWaitWhenTheConditionHolds) {
    auto session = empty_session();
    session->add_source(std::make_unique<EndlessSource>());
    session->start();
    std::atomic<bool> interrupted{false};
    std::thread interrupter([&] {
        std::this_thread::sleep_for(100ms);
        interrupted.store(true);
        session->wake();
    });
    const auto start = Clock::now();
    EXPECT_TRUE(
        session->wait_finished(Clock::time_point::max(), [&] { return interrupted.load(); }));
    EXPECT_LT(Clock::now() - start, 100ms + 10s);
    EXPECT_FALSE(session->finished());
    interrupter.join();
    session->stop();
}

TEST(SessionWait, ASessionWhoseSourcesHaveFinishedDoesNotWait) {
    auto session = empty_session();
    session->add_source(std::make_unique<FiniteSource>(0ms));
    session->start();
    std::this_thread::sleep_for(200ms);
    ASSERT_TRUE(session->finished());
    const auto start = Clock::now();
    EXPECT_TRUE(session->wait_finished(start + 60s));
    EXPECT_LT(Clock::now() - start, 10s);
    session->stop();
}

}  // namespace
}  // namespace fovea::runtime
