#pragma once
// A deterministic demo vehicle: about forty signals with realistic cycle times, driven
// by a 240 s drive cycle that repeats, with a scripted scenario:
//   20-70 s   slow puncture: tyre_pressure_rl falls from 230 to 185 kPa
//   60-100 s  coolant overheat builds (uphill at high load) to about 118 degC
//   90-105 s  wheel_speed_rr drifts 18 % above the other three wheels
//   120-150 s oil_pressure goes silent (stale)
//   130-175 s coolant recovers; 150-158 s the wheel sensor recovers;
//   176-184 s the car stops and the tyre is re-inflated: everything normal again.
// Every value is a pure function of time, the signal and the seed, so a run is
// reproducible sample for sample and can start anywhere in the cycle.

#include <cstdint>
#include <queue>
#include <span>
#include <string_view>
#include <vector>

#include "models/sample.h"

namespace fovea::adapters::sim {

struct SimSignal {
    std::string_view name;
    std::string_view unit;
    double min;
    double max;
    std::int64_t period_ns;
    std::string_view description;
};

// The catalog, in a fixed order; a DemoVehicle's ids follow this order.
std::span<const SimSignal> demo_signals();

inline constexpr double kCycleSeconds = 240.0;

class DemoVehicle {
  public:
    // ids[i] is the SignalId to stamp on samples of demo_signals()[i].
    DemoVehicle(std::vector<models::SignalId> ids, std::uint64_t seed, std::int64_t start_ns = 0);

    // Appends, in time order, every sample due before `until_ns` that was not generated
    // yet. Samples of equal time come in catalog order.
    void generate(std::int64_t until_ns, std::vector<models::Sample>& out);

    // The physical value of catalog entry `index` at time t (no noise, no gaps).
    static double clean_value(std::size_t index, double t_s);

    std::int64_t generated_until() const { return until_ns_; }

  private:
    struct Due {
        std::int64_t t_ns;
        std::uint32_t index;
        bool operator>(const Due& o) const {
            return t_ns != o.t_ns ? t_ns > o.t_ns : index > o.index;
        }
    };
    double noisy_value(std::size_t index, std::int64_t t_ns) const;

    std::vector<models::SignalId> ids_;
    std::uint64_t seed_;
    std::int64_t until_ns_;
    std::priority_queue<Due, std::vector<Due>, std::greater<>> due_;
};

}  // namespace fovea::adapters::sim
