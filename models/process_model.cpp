#include "models/process_model.h"

#include <algorithm>
#include <limits>

namespace fovea::models {

std::size_t HistoryPolicy::capacity_for(const SignalInfo& info) const {
    if (info.expected_period_ns <= 0) return event_capacity;
    const auto wanted = static_cast<std::size_t>(duration_ns / info.expected_period_ns) + 1;
    return std::clamp(wanted, min_capacity, max_capacity);
}

ProcessModel::ProcessModel(const SignalRegistry& registry, const HistoryPolicy& policy)
    : registry_(registry),
      stale_(new std::atomic<bool>[registry.size()]),
      newest_t_(registry.size(), std::numeric_limits<std::int64_t>::min()) {
    histories_.reserve(registry.size());
    for (std::size_t id = 0; id < registry.size(); ++id) {
        histories_.push_back(
            std::make_unique<History>(policy.capacity_for(registry.all()[id]), policy.resident));
        stale_[id].store(false, std::memory_order_relaxed);
    }
}

ProcessModel::Append ProcessModel::append(const Sample& sample) {
    if (sample.signal >= histories_.size()) return Append::UnknownSignal;
    std::int64_t& newest = newest_t_[sample.signal];
    if (sample.t_ns < newest) return Append::OutOfOrder;
    newest = sample.t_ns;
    histories_[sample.signal]->push(sample);
    return Append::Ok;
}

void ProcessModel::insert_history(SignalId id, std::span<const Sample> sorted,
                                  std::vector<std::size_t>& inserted) {
    if (id >= histories_.size() || sorted.empty()) return;
    histories_[id]->merge(sorted, inserted);
    newest_t_[id] = std::max(newest_t_[id], sorted.back().t_ns);
}

void ProcessModel::set_stale(SignalId id, bool stale) {
    stale_[id].store(stale, std::memory_order_release);
}

Quality ProcessModel::current_quality(SignalId id) const {
    const auto newest = latest(id);
    if (!newest) return Quality::uncertain(QualityReason::Stale);  // never heard from
    if (newest->quality.is_bad() || !is_stale(id)) return newest->quality;
    return Quality::uncertain(QualityReason::Stale);
}

}  // namespace fovea::models
