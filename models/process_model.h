#pragma once
// The process model: every signal's history and its current quality.
// Thread contract: append() and set_stale() on the engine thread only (the single
// writer); every const member from any thread.

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "models/ring.h"
#include "models/sample.h"
#include "models/signal_registry.h"

namespace fovea::models {

// How much history each signal keeps: enough entries for `duration` at the signal's
// expected period, within [min_capacity, max_capacity]; event-driven signals get
// `event_capacity`.
struct HistoryPolicy {
    std::int64_t duration_ns = 600'000'000'000;  // 10 minutes
    std::size_t min_capacity = 1024;
    std::size_t max_capacity = std::size_t{1} << 20;
    std::size_t event_capacity = std::size_t{1} << 14;
    // Every ring's memory in use from the start (Ring's `resident`): a live session's
    // histories fill within `duration` anyway, so it holds from its first second the
    // memory it will hold after ten minutes, and a machine short of it says so at start.
    // Left to fill lazily, the pages a ring touches as it fills make the process grow
    // for as long as the slowest signal takes to fill its ring (hours when a signal
    // arrives less often than expected), and with transparent huge pages ("always", the
    // Debian kernel's default) khugepaged rounds each partly used 2 MiB of them up to a
    // whole one in the background: 59 MB of growth in 4.5 minutes of the vcan flood.
    bool resident = false;

    std::size_t capacity_for(const SignalInfo& info) const;
};

class ProcessModel {
  public:
    using History = Ring<Sample>;

    ProcessModel(const SignalRegistry& registry, const HistoryPolicy& policy);

    enum class Append { Ok, UnknownSignal, OutOfOrder };
    // A sample older than the signal's newest one is refused (history stays sorted, so
    // windows can be found by binary search); the caller counts refusals.
    Append append(const Sample& sample);
    // Samples that arrived late (models/late_sample.h), all of one signal and sorted by
    // time: inserted into its history in time order in one merge (Ring::merge says which
    // are left out); the positions in `sorted` of what went in are appended to `inserted`.
    void insert_history(SignalId id, std::span<const Sample> sorted,
                        std::vector<std::size_t>& inserted);
    void set_stale(SignalId id, bool stale);

    std::size_t size() const { return histories_.size(); }
    const SignalRegistry& registry() const { return registry_; }
    const History& history(SignalId id) const { return *histories_[id]; }
    std::optional<Sample> latest(SignalId id) const { return histories_[id]->latest(); }
    bool is_stale(SignalId id) const { return stale_[id].load(std::memory_order_acquire); }
    // The newest sample's quality, degraded to Uncertain/Stale when the signal is overdue
    // (a Bad quality stays Bad: staleness never hides a worse reason).
    Quality current_quality(SignalId id) const;

  private:
    const SignalRegistry& registry_;
    std::vector<std::unique_ptr<History>> histories_;
    std::unique_ptr<std::atomic<bool>[]> stale_;
    std::vector<std::int64_t> newest_t_;  // writer's own
};

}  // namespace fovea::models
