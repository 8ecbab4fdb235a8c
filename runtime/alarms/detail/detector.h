#pragma once
// Raw condition of one rule from the newest inputs, with the rule's deadband (the
// hysteresis depends on whether the condition is active now). Delays are not applied
// here: the alarm engine times them. Engine thread only.

#include <cstdint>
#include <deque>
#include <optional>
#include <utility>
#include <vector>

#include "models/quality.h"
#include "models/sample.h"
#include "runtime/alarms/rule.h"

namespace fovea::runtime::alarms::detail {

// What the alarm engine knows of one signal: its newest sample and whether it is overdue.
struct SignalState {
    double value = 0.0;
    models::Quality quality;
    std::int64_t t_ns = 0;
    bool seen = false;
    bool stale = false;
    bool never_heard = false;  // no sample at all within the stale time after the start

    // Stale degrades Good to Uncertain/stale; Bad stays Bad (staleness never hides worse).
    models::Quality current() const;
};

enum class Verdict : std::uint8_t {
    Inactive,
    Active,
    Hold,  // the inputs say nothing usable (Bad, no data, not a number): keep the condition as it
           // is
};

struct Detection {
    Verdict verdict = Verdict::Inactive;
    double value = 0.0;       // what the rule compared: the value, the rate, the largest deviation
    models::Quality quality;  // the worst quality among the inputs
    models::SignalId signal = models::kInvalidSignal;  // the deciding input
    bool questionable = false;                         // some input is not Good, or overdue
};

// The newest good samples of one signal, long enough to measure a rate over a window.
class RateHistory {
  public:
    explicit RateHistory(std::int64_t window_ns) : window_ns_(window_ns) {}
    void push(std::int64_t t_ns, double value);
    // Change per second between the newest sample and the newest one at least a window
    // older; nullopt until the history spans a window.
    std::optional<double> rate() const;
    // A checkpoint file's (runtime/checkpoint_file.cpp): every member.
    template <class Archive>
    void serialize(Archive& ar, unsigned) {
        ar& window_ns_& samples_;
    }

  private:
    std::int64_t window_ns_;
    std::deque<std::pair<std::int64_t, double>> samples_;
};

Detection detect(const Rule& rule, bool active, const std::vector<SignalState>& signals,
                 const RateHistory* rate);

}  // namespace fovea::runtime::alarms::detail
