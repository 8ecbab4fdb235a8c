#pragma once
// A live SocketCAN bus (classic and FD) on its own thread and Boost.Asio io_context:
// the CAN_RAW socket wrapped in a posix::stream_descriptor, frames read in batches with
// recvmmsg(2), stamped by the kernel (SO_TIMESTAMPNS), each frame recorded (Recorder)
// and decoded, the samples offered to the sink (never blocking; refusals counted).
//
// What else the bus says becomes signals of its own, so the process model, alarms and
// recordings see it like any other value (ids in SocketCanConfig::health):
//   <bus>.bus_state       0 error-active, 1 error-warning, 2 error-passive, 3 bus-off
//   <bus>.tx_errors, <bus>.rx_errors   the controller's error counters (when it sends them)
//   <bus>.frames_dropped  frames the kernel dropped for this socket (SO_RXQ_OVFL), in total
//   <bus>.recording       1 while the bus is recorded, 0 once the recorder stopped (a full
//                         disk: Recorder), the reason in status().last_error at once
//
// Link loss (ENETDOWN, the interface removed or not there yet): every signal of the bus
// gets a sample of quality Bad/no_communication (value NaN) stamped with the moment the
// loss was seen, the state goes Down, and the source retries with exponential backoff
// (SIOCGIFFLAGS while the socket stays bound; a new socket when the interface went
// away) until frames flow again. Nothing needs restarting.
//
// Listen-only: the socket is only ever read. send() is the one write path and refuses
// unless the project enabled `transmit` for this bus.
// Thread contract: start()/stop() from the owning thread; status(), stats(), health(), send()
// from any thread. `decode` runs on the bus's thread.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "adapters/can/bus_state.h"
#include "adapters/can/frame.h"
#include "adapters/can/recorder.h"
#include "adapters/source.h"
#include "models/sample.h"

namespace fovea::adapters::can {

// Signals the source publishes about the bus itself; kInvalidSignal: not published.
struct BusHealthSignals {
    models::SignalId bus_state = models::kInvalidSignal;
    models::SignalId tx_errors = models::kInvalidSignal;
    models::SignalId rx_errors = models::kInvalidSignal;
    models::SignalId frames_dropped = models::kInvalidSignal;
    models::SignalId recording = models::kInvalidSignal;  // only when `record` is set
};

struct SocketCanConfig {
    std::string name = "can";  // the bus's name in the project
    std::string interface = "can0";
    std::uint16_t bus_index = 0;  // CanFrame::bus of every frame
    bool fd = false;              // receive CAN FD frames too
    bool transmit = false;        // allow send(); never otherwise
    int receive_buffer_bytes = 8 << 20;
    std::size_t batch_frames = 64;  // frames per recvmmsg call
    std::chrono::nanoseconds retry_initial = std::chrono::milliseconds(50);
    std::chrono::nanoseconds retry_max = std::chrono::seconds(2);
    // Appends the samples one data frame decodes to (error frames never reach it).
    // Empty: frames are counted and recorded only.
    std::function<void(const CanFrame&, std::vector<models::Sample>&)> decode;
    // Every signal `decode` can produce: these turn Bad when the link is lost.
    std::vector<models::SignalId> signals;
    BusHealthSignals health;
    std::optional<RecorderConfig> record;  // none: no recording
};

// What a bus counts beyond SourceStatus (where frames are data and error frames, errors
// are socket errors, and dropped holds the kernel's drops and the sink's refusals).
struct SocketCanStats {
    std::uint64_t error_frames = 0;
    std::uint64_t kernel_drops = 0;  // frames the kernel dropped for the socket (SO_RXQ_OVFL)
    std::uint64_t link_losses = 0;   // times the link was lost since start()
    // Frames the kernel delivered with a time older than an earlier frame's (their
    // samples carry the newer time; the recording keeps the kernel's).
    std::uint64_t frames_reordered = 0;
};

class SocketCanSource final : public Source {
  public:
    explicit SocketCanSource(SocketCanConfig config);
    ~SocketCanSource() override;

    std::string_view name() const override { return config_.name; }
    void start(models::SampleSink& sink) override;
    void stop() override;
    SourceStatus status() const override;

    BusHealth health() const;
    SocketCanStats stats() const;
    // The recorder's counters and files, valid after stop().
    std::optional<RecorderStats> recorder_stats() const;
    std::vector<std::string> recorder_files() const;

    // Queues one frame for transmission on the bus's thread. Refused with
    // operation_not_permitted unless SocketCanConfig::transmit is set, and with
    // not_connected while the link is down.
    std::error_code send(const CanFrame& frame);

  private:
    class Worker;
    const SocketCanConfig config_;
    std::unique_ptr<Worker> worker_;
    std::thread thread_;

    // Published by the worker for status() and stats().
    friend class Worker;
    SourceCounters status_;
    std::atomic<std::uint64_t> kernel_drops_{0}, error_frames_{0}, link_losses_{0},
        frames_reordered_{0};
    std::atomic<std::uint32_t> health_word_{0};  // BusHealth packed: state, known, tx, rx
    mutable std::mutex mutex_;                   // guards the recorder's results below
    std::optional<RecorderStats> recorder_stats_;
    std::vector<std::string> recorder_files_;
};

}  // namespace fovea::adapters::can
