#pragma once
// Runs the DemoVehicle on its own thread (Boost.Asio timer) and feeds the sink, in real
// time (scaled by `speed`) or as fast as the sink takes it.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "adapters/can/frame.h"
#include "adapters/sim/demo_can.h"
#include "adapters/sim/demo_vehicle.h"
#include "adapters/source.h"

namespace fovea::adapters::sim {

struct SimConfig {
    std::string name = "sim";
    std::uint64_t seed = 1;
    std::vector<models::SignalId> ids;  // one per demo_signals() entry
    double speed = 1.0;                 // data seconds per wall second; 0 = as fast as possible
    std::int64_t start_ns = 0;          // data time of the first sample
    std::int64_t duration_ns = 0;       // stop after this much data time; 0 = run until stopped
    // When set, samples go through CAN: encoded into the DBC's frames and decoded back
    // (the source's thread owns the link from start() on).
    std::shared_ptr<DemoCanLink> can;
};

class SimSource final : public Source {
  public:
    explicit SimSource(SimConfig config);
    ~SimSource() override;

    std::string_view name() const override { return config_.name; }
    void start(models::SampleSink& sink) override;
    void stop() override;
    SourceStatus status() const override;
    bool finished() const override { return finished_.load(); }
    std::optional<std::int64_t> data_time_now() const override;

  private:
    void run_paced(models::SampleSink& sink);
    void run_full_speed(models::SampleSink& sink);
    void deliver(models::SampleSink& sink, bool may_block);

    const SimConfig config_;
    DemoVehicle vehicle_;
    std::vector<models::Sample> batch_;
    std::vector<can::CanFrame> frames_;  // the batch as frames, when through CAN
    std::thread thread_;
    std::atomic<bool> stop_requested_{false};
    std::atomic<bool> finished_{false};
    SourceCounters status_;  // frames: CAN frames sent when through CAN, else samples
    std::atomic<std::int64_t> paced_since_ns_{
        0};  // steady-clock start of a paced run; 0: not pacing
    struct Timer;
    std::unique_ptr<Timer> timer_;
};

}  // namespace fovea::adapters::sim
