#include "adapters/sim/sim_source.h"

#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cassert>
#include <chrono>
#include <functional>

namespace fovea::adapters::sim {

namespace asio = boost::asio;

// Real-time pacing: one io_context and one timer, owned by the source's thread.
struct SimSource::Timer {
    asio::io_context io;
    asio::steady_timer timer{io};
};

namespace {
constexpr auto kPacingTick = std::chrono::milliseconds{10};
constexpr std::int64_t kFullSpeedChunkNs = 100'000'000;  // 100 ms of data per push

bool reached_end(std::int64_t until, const SimConfig& c) {
    return c.duration_ns > 0 && until >= c.start_ns + c.duration_ns;
}
}  // namespace

namespace {
std::vector<models::SignalId> catalog_indices() {
    std::vector<models::SignalId> ids(demo_signals().size());
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<models::SignalId>(i);
    return ids;
}
}  // namespace

SimSource::SimSource(SimConfig config)
    : config_(std::move(config)),
      vehicle_(config_.can ? catalog_indices() : config_.ids, config_.seed, config_.start_ns) {
    assert(config_.ids.size() == demo_signals().size());
}

SimSource::~SimSource() {
    stop();
}

void SimSource::start(models::SampleSink& sink) {
    if (thread_.joinable()) return;
    stop_requested_.store(false);
    status_.set_state(LinkState::Up);
    if (config_.speed <= 0.0) {
        thread_ = std::thread([this, &sink] { run_full_speed(sink); });
    } else {
        timer_ = std::make_unique<Timer>();
        thread_ = std::thread([this, &sink] { run_paced(sink); });
    }
}

void SimSource::stop() {
    if (!thread_.joinable()) return;
    stop_requested_.store(true);
    if (timer_) asio::post(timer_->io, [this] { timer_->io.stop(); });
    thread_.join();
    timer_.reset();
    if (!finished_.load()) status_.set_state(LinkState::Stopped);
}

void SimSource::deliver(models::SampleSink& sink, bool may_block) {
    if (batch_.empty()) return;
    if (config_.can) {  // the vehicle's frames, decoded with the DBC
        frames_.clear();
        config_.can->encode(batch_, frames_);
        batch_.clear();
        config_.can->decode(frames_, config_.ids, batch_);
        status_.add_frames(frames_.size());
    }
    std::size_t taken = batch_.size();
    if (may_block) {
        if (!sink.push(batch_)) taken = 0;
    } else {
        taken = sink.offer(batch_);
    }
    if (!config_.can) status_.add_frames(taken);  // without CAN a frame is a sample
    status_.add_samples(taken);
    status_.add_dropped(batch_.size() - taken);
    batch_.clear();
}

void SimSource::run_full_speed(models::SampleSink& sink) {
    std::int64_t until = config_.start_ns;
    while (!stop_requested_.load(std::memory_order_relaxed)) {
        until += kFullSpeedChunkNs;
        if (config_.duration_ns > 0)
            until = std::min(until, config_.start_ns + config_.duration_ns);
        vehicle_.generate(until, batch_);
        deliver(sink, /*may_block=*/true);
        if (reached_end(until, config_)) {
            finished_.store(true);
            status_.set_state(LinkState::Finished);
            announce_finished();
            return;
        }
    }
}

std::optional<std::int64_t> SimSource::data_time_now() const {
    const std::int64_t since = paced_since_ns_.load();
    if (since == 0 || finished_.load()) return std::nullopt;
    const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                         std::chrono::steady_clock::now().time_since_epoch())
                         .count();
    return config_.start_ns +
           static_cast<std::int64_t>(static_cast<double>(now - since) * config_.speed);
}

void SimSource::run_paced(models::SampleSink& sink) {
    const auto wall_start = std::chrono::steady_clock::now();
    paced_since_ns_.store(
        std::chrono::duration_cast<std::chrono::nanoseconds>(wall_start.time_since_epoch())
            .count());
    std::function<void()> tick = [&] {
        const auto elapsed = std::chrono::duration_cast<std::chrono::nanoseconds>(
            std::chrono::steady_clock::now() - wall_start);
        std::int64_t until =
            config_.start_ns +
            static_cast<std::int64_t>(static_cast<double>(elapsed.count()) * config_.speed);
        if (config_.duration_ns > 0)
            until = std::min(until, config_.start_ns + config_.duration_ns);
        vehicle_.generate(until, batch_);
        deliver(sink, /*may_block=*/false);
        if (reached_end(until, config_)) {
            finished_.store(true);
            status_.set_state(LinkState::Finished);
            announce_finished();
            return;
        }
        timer_->timer.expires_after(kPacingTick);
        timer_->timer.async_wait([&](const boost::system::error_code& ec) {
            if (!ec && !stop_requested_.load()) tick();
        });
    };
    tick();
    timer_->io.run();
}

SourceStatus SimSource::status() const {
    return status_.snapshot();
}

}  // namespace fovea::adapters::sim
