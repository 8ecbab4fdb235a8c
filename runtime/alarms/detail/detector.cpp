#include "runtime/alarms/detail/detector.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace fovea::runtime::alarms::detail {

using models::Quality;
using models::QualityReason;
using models::Severity;

Quality SignalState::current() const {
    if (stale && quality.is_good()) return Quality::uncertain(QualityReason::Stale);
    return quality;
}

void RateHistory::push(std::int64_t t_ns, double value) {
    samples_.emplace_back(t_ns, value);
    // Keep exactly one sample at least a window old: the reference for the rate.
    while (samples_.size() >= 2 && samples_[1].first <= t_ns - window_ns_) samples_.pop_front();
}

std::optional<double> RateHistory::rate() const {
    if (samples_.size() < 2) return std::nullopt;
    const auto& [t0, v0] = samples_.front();
    const auto& [t1, v1] = samples_.back();
    if (t0 > t1 - window_ns_) return std::nullopt;
    return (v1 - v0) / (static_cast<double>(t1 - t0) * 1e-9);
}

namespace {

Quality worse(Quality a, Quality b) {
    return b.severity > a.severity ? b : a;
}

// Hysteresis: the limit to cross depends on whether the condition is active now.
bool above(double v, double limit, double deadband, bool active) {
    return active ? v > limit - deadband : v > limit;
}
bool below(double v, double limit, double deadband, bool active) {
    return active ? v < limit + deadband : v < limit;
}

Detection from_input(const SignalState& in, models::SignalId id) {
    Detection d;
    d.signal = id;
    d.value = in.value;
    d.quality = in.current();
    d.questionable = !d.quality.is_good();
    return d;
}

// Bad quality, no data yet or not a number: a value rule can neither raise nor clear.
bool unusable(const SignalState& in) {
    return !in.seen || in.quality.is_bad() || std::isnan(in.value);
}

Detection detect_deviation(const Rule& rule, bool active, const std::vector<SignalState>& signals) {
    Detection d;
    // The redundant sets are small (a handful of sensors): a stack buffer and a sort.
    std::array<double, 16> buffer{};
    std::vector<double> heap;
    const std::size_t n = rule.signal_ids.size();
    double* values = buffer.data();
    if (n > buffer.size()) {
        heap.resize(n);
        values = heap.data();
    }
    bool usable = true;
    for (std::size_t i = 0; i < n; ++i) {
        const SignalState& in = signals[rule.signal_ids[i]];
        d.quality = worse(d.quality, in.current());
        usable = usable && !unusable(in);
        values[i] = in.value;
    }
    d.questionable = !d.quality.is_good();
    d.signal = rule.signal_ids.front();
    if (!usable) {
        d.verdict = Verdict::Hold;
        return d;
    }
    std::vector<double> sorted_heap;
    std::array<double, 16> sorted_buffer{};
    double* sorted = sorted_buffer.data();
    if (n > sorted_buffer.size()) {
        sorted_heap.assign(values, values + n);
        sorted = sorted_heap.data();
    } else {
        std::copy(values, values + n, sorted);
    }
    std::sort(sorted, sorted + n);
    const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    double worst = -1.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double deviation = std::abs(values[i] - median);
        if (deviation > worst) {
            worst = deviation;
            d.signal = rule.signal_ids[i];
        }
    }
    d.value = worst;
    d.verdict =
        above(worst, rule.limit, rule.deadband, active) ? Verdict::Active : Verdict::Inactive;
    return d;
}

}  // namespace

Detection detect(const Rule& rule, bool active, const std::vector<SignalState>& signals,
                 const RateHistory* rate) {
    if (rule.kind == AlarmKind::Deviation) return detect_deviation(rule, active, signals);
    const models::SignalId id = rule.signal_ids.front();
    const SignalState& in = signals[id];
    Detection d = from_input(in, id);
    auto verdict = [](bool on) { return on ? Verdict::Active : Verdict::Inactive; };
    switch (rule.kind) {
        case AlarmKind::Stale:
            // Overdue, or the source says it lost the link: about quality, so never questionable.
            d.questionable = false;
            if (!in.seen && in.never_heard) {  // silent from the start: no communication at all
                d.quality = Quality::bad(QualityReason::NoCommunication);
                d.verdict = Verdict::Active;
                return d;
            }
            d.verdict = verdict(
                in.seen && (in.stale || (in.quality.is_bad() &&
                                         in.quality.reason == QualityReason::NoCommunication)));
            return d;
        case AlarmKind::BadQuality:
            d.questionable = false;
            d.verdict = verdict(in.seen && in.quality.is_bad());
            return d;
        default:
            break;
    }
    if (unusable(in)) {
        d.verdict = Verdict::Hold;
        d.questionable = in.seen;  // no data yet is not questionable, just unknown
        return d;
    }
    const double v = in.value;
    switch (rule.kind) {
        case AlarmKind::HiHi:
        case AlarmKind::Hi:
            d.verdict = verdict(above(v, rule.limit, rule.deadband, active));
            break;
        case AlarmKind::Lo:
        case AlarmKind::LoLo:
            d.verdict = verdict(below(v, rule.limit, rule.deadband, active));
            break;
        case AlarmKind::State:
            if (rule.bit) {
                const auto bits =
                    static_cast<std::uint64_t>(static_cast<std::int64_t>(std::llround(v)));
                d.verdict = verdict(((bits >> *rule.bit) & 1u) != 0);
            } else {
                d.verdict =
                    verdict(std::abs(v - rule.limit) <= 1e-9 * std::max(1.0, std::abs(rule.limit)));
            }
            break;
        case AlarmKind::RateOfChange: {
            const auto r = rate ? rate->rate() : std::nullopt;
            if (!r) {
                d.verdict = active ? Verdict::Hold : Verdict::Inactive;
                break;
            }
            d.value = *r;
            const double signed_rate = rule.direction == AlarmConfig::Direction::Rising ? *r
                                       : rule.direction == AlarmConfig::Direction::Falling
                                           ? -*r
                                           : std::abs(*r);
            d.verdict = verdict(above(signed_rate, rule.limit, rule.deadband, active));
            break;
        }
        default:
            break;
    }
    return d;
}

}  // namespace fovea::runtime::alarms::detail
