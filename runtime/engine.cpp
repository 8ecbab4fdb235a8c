#include "runtime/engine.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "models/late_sample.h"
#include "runtime/clock.h"

namespace fovea::runtime {

using models::Sample;
using models::SignalId;

namespace {
// How much of a jump in data time is ticked through (advance_to): an hour of ticks is
// well under a second of work, and no check the engine or its rules run waits longer.
constexpr std::int64_t kMaxTickedGapNs = 3'600'000'000'000;
}  // namespace

Engine::Engine(const models::SignalRegistry& registry, const EngineConfig& config)
    : registry_(registry),
      config_(config),
      queue_(config.queue_capacity),
      model_(registry, config.history),
      stale_after_ns_(registry.size(), 0),
      newest_t_(registry.size(), std::numeric_limits<std::int64_t>::min()),
      stale_(registry.size(), 0) {
    for (SignalId id = 0; id < registry.size(); ++id) {
        const std::int64_t period = registry.info(id).expected_period_ns;
        if (period > 0)
            stale_after_ns_[id] = static_cast<std::int64_t>(
                std::llround(config.stale_factor * static_cast<double>(period)));
    }
    batch_.reserve(config.queue_capacity);
}

void Engine::step(std::int64_t now_ns, std::chrono::nanoseconds wait) {
    if (queue_.drain(batch_, wait)) process(batch_);
    // A clock that has caught up with the data (a replay paused at a sample's time) is
    // reported too: otherwise what that sample raised stays unpublished until data time
    // moves on, and a paused replay never shows the alarm it paused at.
    if (now_ns != kDataDriven) reach(now_ns);
    published_data_time_.store(data_time_, std::memory_order_relaxed);
    steps_.fetch_add(1, std::memory_order_relaxed);
}

void Engine::process(std::span<const Sample> batch) {
    std::size_t run_begin = 0;  // samples [run_begin, i) are appended but not yet emitted
    for (std::size_t i = 0; i < batch.size(); ++i) {
        const Sample& s = batch[i];
        if (s.signal == models::kDataTimeMark) {
            emit(batch.subspan(run_begin, i - run_begin));
            run_begin = i + 1;
            reach(s.t_ns);
            continue;
        }
        if (models::is_late(s)) {
            emit(batch.subspan(run_begin, i - run_begin));
            std::size_t end = i + 1;
            while (end < batch.size() && models::is_late(batch[end])) ++end;
            insert_late(batch.subspan(i, end - i));
            run_begin = end;
            i = end - 1;
            continue;
        }
        if (!time_started_ || s.t_ns >= next_tick_ ||
            (s.signal < stale_.size() && stale_[s.signal])) {
            // Something time-driven may happen before this sample: report what came
            // before it first, so observers see everything in data order.
            emit(batch.subspan(run_begin, i - run_begin));
            run_begin = i;
            advance_to(s.t_ns);
            if (s.signal < stale_.size() && stale_[s.signal]) {
                stale_[s.signal] = 0;
                model_.set_stale(s.signal, false);
                for (auto* o : observers_) o->on_staleness(s.signal, s.t_ns, false);
            }
        } else if (s.t_ns > data_time_) {
            data_time_ = s.t_ns;
        }
        const auto result = model_.append(s);
        if (result == models::ProcessModel::Append::Ok) {
            newest_t_[s.signal] = s.t_ns;
            // Counted as it goes, not once per batch: a checkpoint taken by an observer in
            // the middle of the batch copies the count. One writer: a plain load and store.
            appended_.store(appended_.load(std::memory_order_relaxed) + 1,
                            std::memory_order_relaxed);
            continue;
        }
        // Refused: keep it out of the observers' view.
        emit(batch.subspan(run_begin, i - run_begin));
        run_begin = i + 1;
        if (result == models::ProcessModel::Append::UnknownSignal)
            unknown_signal_.fetch_add(1, std::memory_order_relaxed);
        else
            out_of_order_.fetch_add(1, std::memory_order_relaxed);
    }
    emit(batch.subspan(run_begin));
}

void Engine::insert_late(std::span<const Sample> run) {
    // Each signal's samples sorted by time, merged once; stable, so of two late samples
    // at one time the first to arrive is kept.
    late_order_.resize(run.size());
    for (std::uint32_t i = 0; i < run.size(); ++i) late_order_[i] = i;
    std::stable_sort(late_order_.begin(), late_order_.end(), [&](std::uint32_t a, std::uint32_t b) {
        return run[a].signal != run[b].signal ? run[a].signal < run[b].signal
                                              : run[a].t_ns < run[b].t_ns;
    });
    late_sorted_.clear();
    for (const std::uint32_t i : late_order_)
        late_sorted_.push_back(models::without_late_bit(run[i]));
    late_in_.assign(run.size(), 0);
    for (std::size_t begin = 0; begin < late_sorted_.size();) {
        const SignalId id = late_sorted_[begin].signal;
        std::size_t end = begin + 1;
        while (end < late_sorted_.size() && late_sorted_[end].signal == id) ++end;
        if (id < model_.size()) {
            late_taken_.clear();
            model_.insert_history(
                id, std::span<const Sample>(late_sorted_.data() + begin, end - begin), late_taken_);
            for (const std::size_t k : late_taken_) late_in_[late_order_[begin + k]] = 1;
        } else {
            unknown_signal_.fetch_add(end - begin, std::memory_order_relaxed);
        }
        begin = end;
    }
    late_kept_.clear();
    for (std::size_t i = 0; i < run.size(); ++i)
        if (late_in_[i]) late_kept_.push_back(models::without_late_bit(run[i]));
    late_count_.fetch_add(late_kept_.size(), std::memory_order_relaxed);
    if (late_kept_.empty()) return;
    for (auto* o : observers_) o->on_late_samples(late_kept_);
}

void Engine::reach(std::int64_t t_ns) {
    if (time_started_ && t_ns < data_time_) return;  // behind the data: nothing new
    advance_to(t_ns);
    // Once per data time: a paused replay's clock (or its marks) says the same time
    // again at every step.
    if (data_time_ == reported_time_) return;
    for (auto* o : observers_) o->on_time(data_time_);
    reported_time_ = data_time_;
}

void Engine::emit(std::span<const Sample> run) {
    if (run.empty()) return;
    for (auto* o : observers_) o->on_samples(run);
}

void Engine::advance_to(std::int64_t t_ns) {
    if (!time_started_) {
        time_started_ = true;
        data_time_ = t_ns;
        next_tick_ = (t_ns / config_.tick_ns + 1) * config_.tick_ns;
        return;
    }
    if (t_ns <= data_time_) return;
    // Run the checks at every tick boundary passed, so a late batch gives the same
    // result as samples that trickled in one by one. A jump longer than kMaxTickedGapNs
    // (a source stamping samples years before the wall clock, a log paused for days) is
    // ticked through for that long and then checked once at its end, where whatever fell
    // due later is reported: ticking it all through took minutes to years.
    const std::int64_t ticked_until = data_time_ + kMaxTickedGapNs;
    while (next_tick_ <= t_ns) {
        data_time_ = next_tick_;
        check_staleness(next_tick_);
        for (auto* o : observers_) o->on_time(next_tick_);
        next_tick_ += config_.tick_ns;
        if (next_tick_ > ticked_until && next_tick_ <= t_ns)
            next_tick_ = t_ns / config_.tick_ns * config_.tick_ns;  // the last boundary <= t_ns
    }
    data_time_ = t_ns;
}

void Engine::check_staleness(std::int64_t t_ns) {
    for (SignalId id = 0; id < stale_after_ns_.size(); ++id) {
        const std::int64_t after = stale_after_ns_[id];
        if (after == 0 || stale_[id]) continue;
        const std::int64_t newest = newest_t_[id];
        if (newest == std::numeric_limits<std::int64_t>::min()) continue;  // never heard from
        if (t_ns - newest < after) continue;
        stale_[id] = 1;
        model_.set_stale(id, true);
        for (auto* o : observers_) o->on_staleness(id, newest + after, true);
    }
}

struct Engine::State {
    std::vector<std::vector<Sample>> history;  // per signal, oldest first
    std::vector<std::int64_t> newest_t;
    std::vector<char> stale;
    bool time_started;
    std::int64_t data_time, next_tick, reported_time;
    std::uint64_t appended, unknown_signal, out_of_order;
};

std::shared_ptr<const Engine::State> Engine::save_state(std::int64_t history_ns) const {
    auto state = std::make_shared<State>();
    state->history.resize(model_.size());
    for (SignalId id = 0; id < model_.size(); ++id) {
        auto& samples = state->history[id];
        model_.history(id).read_window(data_time_ - history_ns, data_time_, samples);
        // The newest sample always: it is the signal's value, and the model refuses samples
        // older than it.
        if (samples.empty())
            if (const auto latest = model_.latest(id)) samples.push_back(*latest);
    }
    state->newest_t = newest_t_;
    state->stale = stale_;
    state->time_started = time_started_;
    state->data_time = data_time_;
    // Inside a tick's callbacks (advance_to) next_tick_ is still that tick; after it, the
    // engine goes on from the next one.
    state->next_tick =
        time_started_ && data_time_ == next_tick_ ? next_tick_ + config_.tick_ns : next_tick_;
    state->reported_time = reported_time_;
    state->appended = appended_.load(std::memory_order_relaxed);
    state->unknown_signal = unknown_signal_.load(std::memory_order_relaxed);
    state->out_of_order = out_of_order_.load(std::memory_order_relaxed);
    return state;
}

void Engine::restore_state(const State& state) {
    for (SignalId id = 0; id < state.history.size() && id < model_.size(); ++id) {
        for (const Sample& s : state.history[id]) (void)model_.append(s);
        model_.set_stale(id, state.stale[id] != 0);
    }
    newest_t_ = state.newest_t;
    stale_ = state.stale;
    time_started_ = state.time_started;
    data_time_ = state.data_time;
    next_tick_ = state.next_tick;
    reported_time_ = state.reported_time;
    appended_.store(state.appended, std::memory_order_relaxed);
    unknown_signal_.store(state.unknown_signal, std::memory_order_relaxed);
    out_of_order_.store(state.out_of_order, std::memory_order_relaxed);
    published_data_time_.store(data_time_, std::memory_order_relaxed);
}

EngineStats Engine::stats() const {
    return {queue_.stats(),
            appended_.load(std::memory_order_relaxed),
            unknown_signal_.load(std::memory_order_relaxed),
            out_of_order_.load(std::memory_order_relaxed),
            steps_.load(std::memory_order_relaxed),
            published_data_time_.load(std::memory_order_relaxed)};
}

}  // namespace fovea::runtime
