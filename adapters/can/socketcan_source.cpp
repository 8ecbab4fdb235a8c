#include "adapters/can/socketcan_source.h"

#include <linux/can.h>
#include <unistd.h>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <limits>

#include "adapters/can/backoff.h"
#include "adapters/can/detail/can_socket.h"
#include "adapters/can/drop_counter.h"

namespace fovea::adapters::can {

namespace asio = boost::asio;
using models::Quality;
using models::QualityReason;
using models::Sample;

namespace {

// Wall time, the scale of SO_TIMESTAMPNS: for frames that come without a stamp and for
// the moment a link loss is seen. (The I/O layer reads clocks; logic gets time passed in.)
std::int64_t wall_now() {
    timespec ts;
    ::clock_gettime(CLOCK_REALTIME, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::uint32_t pack(const BusHealth& h) {
    return static_cast<std::uint32_t>(h.state) | (h.counters_known ? 1u << 8 : 0u) |
           static_cast<std::uint32_t>(h.tx_errors) << 16 |
           static_cast<std::uint32_t>(h.rx_errors) << 24;
}

BusHealth unpack(std::uint32_t w) {
    return {static_cast<BusState>(w & 0xFF), ((w >> 8) & 1) != 0,
            static_cast<std::uint8_t>(w >> 16), static_cast<std::uint8_t>(w >> 24)};
}

bool would_block(const std::error_code& ec) {
    return ec.value() == EAGAIN || ec.value() == EWOULDBLOCK;
}

// Errors after which the socket itself is useless and a new one must be bound.
bool needs_new_socket(const std::error_code& ec) {
    return ec.value() != ENETDOWN;
}

constexpr int kMaxBatchesPerWakeup = 16;  // then let timers run

}  // namespace

// Everything that lives on the bus's thread.
class SocketCanSource::Worker {
  public:
    Worker(SocketCanSource& owner, models::SampleSink& sink)
        : owner_(owner),
          cfg_(owner.config_),
          sink_(sink),
          receiver_(cfg_.batch_frames),
          backoff_(cfg_.retry_initial, cfg_.retry_max) {
        if (cfg_.record) recorder_.emplace(*cfg_.record);
        batch_.reserve(cfg_.batch_frames * 8);
    }

    void run() {
        auto keep_running = asio::make_work_guard(io_);
        asio::post(io_, [this] { connect(); });
        if (recorder_) {
            push(cfg_.health.recording, wall_now(), 1, Quality::good());
            deliver();
            schedule_flush();
        }
        io_.run();
        // Stopped: what was received is recorded and flushed before the thread ends.
        deliver();
        if (recorder_) {
            recorder_->close(wall_now());
            std::lock_guard lock(owner_.mutex_);
            owner_.recorder_stats_ = recorder_->stats();
            owner_.recorder_files_.clear();
            for (const auto& f : recorder_->files()) owner_.recorder_files_.push_back(f.string());
            if (!recorder_->stats().last_error.empty())
                owner_.status_.set_last_error(recorder_->stats().last_error);
        }
        boost::system::error_code ignored;
        socket_.close(ignored);
    }

    void stop() {
        asio::post(io_, [this] { io_.stop(); });
    }

    void send(const CanFrame& f) {
        asio::post(io_, [this, f] { write_frame(f); });
    }

    bool up() const { return up_.load(); }

  private:
    void connect() {
        boost::system::error_code ignored;
        socket_.close(ignored);
        detail::OpenedSocket opened;
        std::string what;
        const std::error_code ec = detail::open_can_socket(
            cfg_.interface, {.fd = cfg_.fd, .receive_buffer_bytes = cfg_.receive_buffer_bytes},
            opened, what);
        if (ec) {
            link_lost(ec, what);
            retry_after_backoff([this] { connect(); });
            return;
        }
        socket_.assign(opened.fd);
        drops_.new_socket();
        wait_readable();
        check_link();
    }

    // While the socket is bound but the link down: ask the interface until it is up.
    void check_link() {
        bool is_up = false;
        const std::error_code ec =
            detail::interface_up(socket_.native_handle(), cfg_.interface, is_up);
        if (ec) {
            link_lost(ec, "interface " + cfg_.interface);
            retry_after_backoff([this] { connect(); });
        } else if (is_up) {
            link_up(wall_now());
        } else {
            link_lost(std::make_error_code(std::errc::network_down), cfg_.interface + " is down");
            retry_after_backoff([this] { check_link(); });
        }
    }

    template <class F>
    void retry_after_backoff(F next) {
        retry_.expires_after(backoff_.next());
        retry_.async_wait([this, next](const boost::system::error_code& ec) {
            if (!ec) next();
        });
    }

    void wait_readable() {
        socket_.async_wait(asio::posix::stream_descriptor::wait_read,
                           [this](const boost::system::error_code& ec) {
                               if (ec == asio::error::operation_aborted) return;
                               read_available();
                           });
    }

    void read_available() {
        std::error_code failure;
        for (int round = 0; round < kMaxBatchesPerWakeup || failure; ++round) {
            std::span<const detail::ReceivedFrame> frames;
            const std::error_code ec = receiver_.receive(socket_.native_handle(), frames);
            if (ec) {
                if (ec.value() == EINTR) continue;
                if (would_block(ec)) break;
                // The kernel reports a link error before the frames still queued; read
                // those first (their times precede the loss), then act on it.
                if (failure) break;  // a second error while draining: stop here
                failure = ec;
                continue;
            }
            for (const auto& r : frames) handle(r);
            deliver();
            if (frames.size() < cfg_.batch_frames && !failure) break;
        }
        if (recorder_) poll_recorder();
        if (!failure) {
            wait_readable();
            return;
        }
        link_lost(failure, "receiving on " + cfg_.interface);
        if (needs_new_socket(failure)) {
            boost::system::error_code ignored;
            socket_.close(ignored);
            retry_after_backoff([this] { connect(); });
        } else {
            wait_readable();  // frames arriving again mean the link is back
            retry_.cancel();
            retry_after_backoff([this] { check_link(); });
        }
    }

    void handle(const detail::ReceivedFrame& r) {
        if (r.malformed) {
            owner_.status_.add_errors();
            set_error("a frame of unexpected size on " + cfg_.interface);
            return;
        }
        CanFrame f = r.frame;
        if (!r.has_time) f.t_ns = wall_now();
        f.bus = cfg_.bus_index;
        if (!up_.load(std::memory_order_relaxed))
            link_up(std::max(f.t_ns, newest_t_));  // frames flow again
        if (r.has_drop_count) count_drops(r.drop_count, f.t_ns);
        if (recorder_) recorder_->frame(f);  // with the kernel's own time, as candump has it
        // The kernel stamps a frame when it is queued to a CPU's backlog; when the sender
        // moved between CPUs, frames can arrive some microseconds out of time order.
        // Their samples take the newest time seen: the process model keeps each signal's
        // history in time order and would refuse them.
        if (f.t_ns < newest_t_) {
            f.t_ns = newest_t_;
            owner_.frames_reordered_.fetch_add(1, std::memory_order_relaxed);
        }
        newest_t_ = f.t_ns;
        owner_.status_.add_frames();
        if (f.error()) {
            owner_.error_frames_.fetch_add(1, std::memory_order_relaxed);
            if (auto changed = tracker_.on_error_frame(f)) bus_health_changed(f.t_ns, *changed);
        } else if (cfg_.decode) {
            cfg_.decode(f, batch_);
        }
    }

    // SO_RXQ_OVFL: the counter a frame carries counts what was lost before it was queued.
    void count_drops(std::uint32_t kernel_count, std::int64_t t) {
        const std::uint64_t lost = drops_.update(kernel_count);
        if (!lost) return;
        owner_.kernel_drops_.store(drops_.total(), std::memory_order_relaxed);
        owner_.status_.add_dropped(lost);
        if (recorder_)
            recorder_->note(t, "dropped " + std::to_string(lost) +
                                   " frames (kernel receive queue full; " +
                                   std::to_string(drops_.total()) + " in total)");
        push(cfg_.health.frames_dropped, std::max(t, newest_t_),
             static_cast<double>(drops_.total()), Quality::good());
    }

    void bus_health_changed(std::int64_t t, const BusHealth& h) {
        owner_.health_word_.store(pack(h));
        publish_state();
        push_health(t, Quality::good(), /*with_drops=*/false);
        if (recorder_) {
            std::string text = "bus-state " + std::string(to_string(h.state));
            if (h.counters_known)
                text += " tx-errors " + std::to_string(h.tx_errors) + " rx-errors " +
                        std::to_string(h.rx_errors);
            recorder_->note(t, text);
        }
    }

    void link_up(std::int64_t t) {
        // Frames flowing again and a link check whose timer had already expired (asio
        // cannot cancel a handler once queued) can both find the link up: once is news.
        if (up_.exchange(true)) return;
        retry_.cancel();
        backoff_.reset();
        tracker_.reset();  // a controller (re)starts error-active with zero counters
        owner_.health_word_.store(pack(tracker_.health()));
        publish_state();
        newest_t_ = std::max(newest_t_, t);
        push_health(t, Quality::good(), /*with_drops=*/true);
        deliver();
        if (recorder_) recorder_->note(t, "link up");
        bad_pushed_ = false;
    }

    // Pushes Bad/no_communication for every signal of the bus, once per loss.
    void link_lost(const std::error_code& ec, const std::string& what) {
        set_error(what + ": " + ec.message());
        const bool was_up = up_.exchange(false);
        publish_state();
        if (!was_up && bad_pushed_) return;  // still down: a failed retry is not news
        bad_pushed_ = true;
        owner_.status_.add_errors();
        if (was_up) owner_.link_losses_.fetch_add(1, std::memory_order_relaxed);
        // Never older than a frame already delivered: the engine refuses samples that
        // go back in time.
        const std::int64_t t = std::max(wall_now(), newest_t_ + 1);
        newest_t_ = t;
        const Quality bad = Quality::bad(QualityReason::NoCommunication);
        const double nan = std::numeric_limits<double>::quiet_NaN();
        for (const models::SignalId id : cfg_.signals) batch_.push_back({t, nan, id, bad});
        push_health(t, bad, /*with_drops=*/true);
        deliver();
        if (recorder_) {
            recorder_->note(t, "link down (" + ec.message() + ")");
            recorder_->flush();
        }
    }

    void push_health(std::int64_t t, Quality q, bool with_drops) {
        const BusHealth& h = tracker_.health();
        const double nan = std::numeric_limits<double>::quiet_NaN();
        const bool bad = q.is_bad();
        push(cfg_.health.bus_state, t, bad ? nan : static_cast<double>(h.state), q);
        push(cfg_.health.tx_errors, t, bad ? nan : h.tx_errors, q);
        push(cfg_.health.rx_errors, t, bad ? nan : h.rx_errors, q);
        if (with_drops)
            push(cfg_.health.frames_dropped, t, bad ? nan : static_cast<double>(drops_.total()), q);
    }

    void push(models::SignalId id, std::int64_t t, double value, Quality q) {
        if (id != models::kInvalidSignal) batch_.push_back({t, value, id, q});
    }

    void deliver() {
        if (batch_.empty()) return;
        const std::size_t taken = sink_.offer(batch_);
        owner_.status_.add_samples(taken);
        owner_.status_.add_dropped(batch_.size() - taken);
        batch_.clear();
    }

    void publish_state() {
        LinkState s = LinkState::Down;
        if (up_.load()) {
            const BusState b = tracker_.health().state;
            s = b >= BusState::ErrorPassive ? LinkState::Degraded : LinkState::Up;
        }
        owner_.status_.set_state(s);
    }

    void schedule_flush() {
        flush_timer_.expires_after(std::chrono::nanoseconds(
            std::max<std::int64_t>(recorder_->poll_interval_ns(), 1'000'000)));
        flush_timer_.async_wait([this](const boost::system::error_code& ec) {
            if (ec) return;
            poll_recorder();
            schedule_flush();
        });
    }

    // Writes out what is due; the moment the recorder stops (a full disk), says so at
    // once: `<bus>.recording` turns 0 and the reason is the source's last error.
    void poll_recorder() {
        recorder_->poll(wall_now());
        if (!recorder_->stats().stopped || recording_stop_published_) return;
        recording_stop_published_ = true;
        owner_.status_.add_errors();
        set_error(recorder_->stats().last_error);
        push(cfg_.health.recording, std::max(wall_now(), newest_t_), 0, Quality::good());
        deliver();
    }

    void write_frame(const CanFrame& f) {
        canfd_frame raw{};
        raw.can_id = f.id | (f.extended() ? CAN_EFF_FLAG : 0u) | (f.remote() ? CAN_RTR_FLAG : 0u) |
                     (f.error() ? CAN_ERR_FLAG : 0u);
        raw.len = f.len;
        if (f.flags & CanFrame::kBrs) raw.flags |= CANFD_BRS;
        std::memcpy(raw.data, f.data.data(), std::min<std::size_t>(f.len, sizeof raw.data));
        const std::size_t size = f.fd() ? CANFD_MTU : CAN_MTU;
        if (!socket_.is_open() ||
            ::write(socket_.native_handle(), &raw, size) != static_cast<ssize_t>(size)) {
            owner_.status_.add_errors();
            set_error("sending on " + cfg_.interface + ": " +
                      std::strerror(socket_.is_open() ? errno : ENOTCONN));
        }
    }

    void set_error(std::string text) { owner_.status_.set_last_error(std::move(text)); }

    SocketCanSource& owner_;
    const SocketCanConfig& cfg_;
    models::SampleSink& sink_;

  public:
    asio::io_context io_;

  private:
    asio::posix::stream_descriptor socket_{io_};
    asio::steady_timer retry_{io_};
    asio::steady_timer flush_timer_{io_};
    detail::BatchReceiver receiver_;
    std::optional<Recorder> recorder_;
    BusStateTracker tracker_;
    DropCounter drops_;
    Backoff backoff_;
    std::vector<Sample> batch_;
    std::atomic<bool> up_{false};
    bool bad_pushed_ = false;
    bool recording_stop_published_ = false;
    std::int64_t newest_t_ = 0;
};

SocketCanSource::SocketCanSource(SocketCanConfig config) : config_(std::move(config)) {}

SocketCanSource::~SocketCanSource() {
    stop();
}

void SocketCanSource::start(models::SampleSink& sink) {
    if (thread_.joinable()) return;
    status_.set_state(LinkState::Connecting);
    {
        std::lock_guard lock(mutex_);
        worker_ = std::make_unique<Worker>(*this, sink);
    }
    thread_ = std::thread([this] { worker_->run(); });
}

void SocketCanSource::stop() {
    if (!thread_.joinable()) return;
    worker_->stop();
    thread_.join();
    std::lock_guard lock(mutex_);
    worker_.reset();
    status_.set_state(LinkState::Stopped);
}

SourceStatus SocketCanSource::status() const {
    return status_.snapshot();
}

SocketCanStats SocketCanSource::stats() const {
    return {.error_frames = error_frames_.load(std::memory_order_relaxed),
            .kernel_drops = kernel_drops_.load(std::memory_order_relaxed),
            .link_losses = link_losses_.load(std::memory_order_relaxed),
            .frames_reordered = frames_reordered_.load(std::memory_order_relaxed)};
}

BusHealth SocketCanSource::health() const {
    return unpack(health_word_.load());
}

std::optional<RecorderStats> SocketCanSource::recorder_stats() const {
    std::lock_guard lock(mutex_);
    return recorder_stats_;
}

std::vector<std::string> SocketCanSource::recorder_files() const {
    std::lock_guard lock(mutex_);
    return recorder_files_;
}

std::error_code SocketCanSource::send(const CanFrame& frame) {
    if (!config_.transmit) return std::make_error_code(std::errc::operation_not_permitted);
    std::lock_guard lock(mutex_);
    if (!worker_ || !worker_->up()) return std::make_error_code(std::errc::not_connected);
    worker_->send(frame);
    return {};
}

}  // namespace fovea::adapters::can
