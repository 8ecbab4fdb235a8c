#include "runtime/checkpoint.h"

#include <algorithm>
#include <limits>

namespace fovea::runtime {

Checkpoint take_checkpoint(Session& session, std::int64_t history_ns) {
    return {session.engine().data_time(), session.engine().save_state(history_ns),
            session.alarms().save_state(), session.doi().save_state()};
}

void restore_checkpoint(Session& session, const Checkpoint& checkpoint) {
    session.engine().restore_state(*checkpoint.engine);
    session.alarms().restore_state(*checkpoint.alarms);
    session.doi().restore_state(*checkpoint.doi);
}

std::int64_t history_window(const Project& project) {
    std::int64_t window = project.sdof.window_ns;
    for (const auto& group : project.groups) {
        window = std::max(window, group.options.history_ns);
        for (const auto& level : group.lod)
            window = std::max(window, level.level.options.history_ns);
    }
    return window;
}

Checkpointer::Checkpointer(Session& session, Options options, std::vector<Checkpoint> earlier)
    : session_(session),
      options_(options),
      tick_ns_(EngineConfig{}.tick_ns),
      every_ns_(options.every_ns),
      next_(std::numeric_limits<std::int64_t>::min()),
      taken_(std::move(earlier)) {}

void Checkpointer::on_time(std::int64_t t_ns) {
    // Only at tick boundaries: there every sample before t is in and none at t (a data-time
    // mark at t promises that nothing at or before t follows, so samples at t may be in).
    // A mark on a boundary comes after the tick's own call, which has moved next_ on.
    if (t_ns < next_ || t_ns % tick_ns_ != 0) return;
    next_ = (t_ns / every_ns_ + 1) * every_ns_;
    const auto later = [](const Checkpoint& c, std::int64_t t) { return c.t_ns < t; };
    {
        std::lock_guard lock(mutex_);
        const auto at = std::lower_bound(taken_.begin(), taken_.end(), t_ns, later);
        if (at != taken_.end() && at->t_ns == t_ns) return;  // an earlier session took it
    }
    Checkpoint checkpoint = take_checkpoint(session_, options_.history_ns);
    std::lock_guard lock(mutex_);
    taken_.insert(std::lower_bound(taken_.begin(), taken_.end(), t_ns, later),
                  std::move(checkpoint));
    if (taken_.size() > options_.max_count) thin_out();
}

void Checkpointer::thin_out() {
    every_ns_ *= 2;
    std::vector<Checkpoint> kept;
    for (std::size_t i = 0; i < taken_.size(); i += 2) kept.push_back(std::move(taken_[i]));
    taken_ = std::move(kept);
}

std::vector<Checkpoint> Checkpointer::all() const {
    std::lock_guard lock(mutex_);
    return taken_;
}

std::optional<Checkpoint> Checkpointer::at_or_before(std::int64_t t_ns) const {
    std::lock_guard lock(mutex_);
    const auto after =
        std::upper_bound(taken_.begin(), taken_.end(), t_ns,
                         [](std::int64_t t, const Checkpoint& c) { return t < c.t_ns; });
    if (after == taken_.begin()) return std::nullopt;
    return *std::prev(after);
}

std::size_t Checkpointer::size() const {
    std::lock_guard lock(mutex_);
    return taken_.size();
}

}  // namespace fovea::runtime
