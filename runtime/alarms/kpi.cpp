#include "runtime/alarms/kpi.h"

#include <algorithm>

namespace fovea::runtime::alarms {

KpiTracker::KpiTracker(const AlarmSettings& settings, std::size_t rules)
    : settings_(settings),
      chatter_count_(rules, 0),
      chattering_(rules, 0),
      chattered_(rules, 0),
      per_rule_(rules, 0) {}

void KpiTracker::observe(std::int64_t t_ns) {
    if (!started_) {
        started_ = true;
        first_t_ = t_ns;
    }
    last_t_ = std::max(last_t_, t_ns);
}

void KpiTracker::annunciated(std::uint32_t rule, std::int64_t t_ns, std::vector<KpiEvent>& out) {
    observe(t_ns);
    ++annunciated_;
    ++per_rule_[rule];
    window_.push_back({t_ns, rule});
    chatter_.push_back({t_ns, rule});
    const auto in_window = static_cast<std::uint32_t>(window_.size());
    peak_ = std::max(peak_, in_window);
    if (++chatter_count_[rule] >= static_cast<std::uint32_t>(settings_.chatter_count) &&
        !chattering_[rule]) {
        chattering_[rule] = 1;
        ++chattering_now_;
        if (!chattered_[rule]) {
            chattered_[rule] = 1;
            ++chattered_total_;
        }
        out.push_back({KpiEvent::Kind::ChatterStart, t_ns, rule, chatter_count_[rule]});
    }
    if (!flood_ && in_window > static_cast<std::uint32_t>(settings_.flood_start)) {
        flood_ = true;
        flood_since_ = t_ns;
        first_out_ = window_.front().rule;
        ++floods_;
        out.push_back({KpiEvent::Kind::FloodStart, t_ns, kNoRule, in_window});
        out.push_back({KpiEvent::Kind::FirstOut, t_ns, first_out_, in_window});
    }
}

std::int64_t KpiTracker::next_expiry() const {
    std::int64_t next = kNever;
    if (!window_.empty()) next = window_.front().t_ns + settings_.kpi_window_ns;
    if (!chatter_.empty())
        next = std::min(next, chatter_.front().t_ns + settings_.chatter_window_ns);
    return next;
}

void KpiTracker::advance(std::int64_t t_ns, std::vector<KpiEvent>& out) {
    for (;;) {
        const std::int64_t flood_expiry =
            window_.empty() ? kNever : window_.front().t_ns + settings_.kpi_window_ns;
        const std::int64_t chatter_expiry =
            chatter_.empty() ? kNever : chatter_.front().t_ns + settings_.chatter_window_ns;
        const std::int64_t at = std::min(flood_expiry, chatter_expiry);
        if (at > t_ns) break;
        if (chatter_expiry == at) {
            const std::uint32_t rule = chatter_.front().rule;
            chatter_.pop_front();
            if (--chatter_count_[rule] < static_cast<std::uint32_t>(settings_.chatter_count) &&
                chattering_[rule]) {
                chattering_[rule] = 0;
                --chattering_now_;
                out.push_back({KpiEvent::Kind::ChatterEnd, at, rule, chatter_count_[rule]});
            }
        } else {
            window_.pop_front();
            if (flood_ && window_.size() < static_cast<std::size_t>(settings_.flood_end)) {
                flood_ = false;
                closed_flood_ns_ += at - flood_since_;
                out.push_back({KpiEvent::Kind::FloodEnd, at, kNoRule,
                               static_cast<std::uint32_t>(window_.size())});
            }
        }
    }
    observe(t_ns);
}

KpiView KpiTracker::view(std::int64_t now_ns) const {
    KpiView v;
    v.annunciated = annunciated_;
    v.in_window = static_cast<std::uint32_t>(window_.size());
    v.peak_in_window = peak_;
    v.observed_ns = started_ ? std::max(now_ns, last_t_) - first_t_ : 0;
    // Over less than one window, the count so far is the best estimate of the rate.
    const double windows = std::max(
        1.0, static_cast<double>(v.observed_ns) / static_cast<double>(settings_.kpi_window_ns));
    v.average_per_window = static_cast<double>(annunciated_) / windows;
    v.flood = flood_;
    v.flood_since_ns = flood_since_;
    v.first_out_rule = first_out_;
    v.floods = floods_;
    v.time_in_flood_ns =
        closed_flood_ns_ + (flood_ ? std::max<std::int64_t>(0, now_ns - flood_since_) : 0);
    v.chattering_now = chattering_now_;
    v.chattered = chattered_total_;
    return v;
}

}  // namespace fovea::runtime::alarms
