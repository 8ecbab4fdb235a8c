#include "runtime/checkpoint.h"

#include <algorithm>
#include <limits>

namespace fovea::runtime {

namespace {

bool earlier(const Checkpoint& c, std::int64_t t_ns) {
    return c.t_ns < t_ns;
}

}  // namespace

Checkpoint take_checkpoint(Session& session, std::int64_t history_ns) {
    return {session.engine().data_time(), history_ns, session.engine().save_state(history_ns),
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
    const std::int64_t history =
        options_.rings_from_ns == std::numeric_limits<std::int64_t>::min()
            ? options_.history_ns
            : std::clamp(t_ns - options_.rings_from_ns, std::int64_t{0}, options_.history_ns);
    {
        std::lock_guard lock(mutex_);
        const auto at = std::lower_bound(taken_.begin(), taken_.end(), t_ns, earlier);
        if (at != taken_.end() && at->t_ns == t_ns && at->history_ns >= history)
            return;  // an earlier session took it
    }
    Checkpoint checkpoint = take_checkpoint(session_, history);
    std::lock_guard lock(mutex_);
    insert(std::move(checkpoint));
    if (own_count() > options_.max_count) thin_out();
}

void Checkpointer::add(std::vector<Checkpoint> more) {
    std::lock_guard lock(mutex_);
    for (Checkpoint& c : more) insert(std::move(c));
}

std::size_t Checkpointer::own_count() const {
    return static_cast<std::size_t>(
        std::count_if(taken_.begin(), taken_.end(),
                      [this](const Checkpoint& c) { return c.history_ns >= options_.history_ns; }));
}

void Checkpointer::insert(Checkpoint checkpoint) {
    const auto at = std::lower_bound(taken_.begin(), taken_.end(), checkpoint.t_ns, earlier);
    if (at == taken_.end() || at->t_ns != checkpoint.t_ns)
        taken_.insert(at, std::move(checkpoint));
    else if (at->history_ns < checkpoint.history_ns)
        *at = std::move(checkpoint);
}

void Checkpointer::thin_out() {
    every_ns_ *= 2;
    std::vector<Checkpoint> kept;
    std::size_t own = 0;
    for (Checkpoint& c : taken_)
        if (c.history_ns < options_.history_ns || own++ % 2 == 0) kept.push_back(std::move(c));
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
