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
      queue_(config.queue_capacity, config.history.resident),
      model_(registry, config.history),
      stale_after_ns_(registry.size(), 0) {
    state_.newest_t.assign(registry.size(), std::numeric_limits<std::int64_t>::min());
    state_.stale.assign(registry.size(), 0);
    for (SignalId id = 0; id < registry.size(); ++id) {
        const std::int64_t period = registry.info(id).expected_period_ns;
        if (period > 0)
            stale_after_ns_[id] = static_cast<std::int64_t>(
                std::llround(config.stale_factor * static_cast<double>(period)));
    }
    // The drained batch is the queue's other buffer (drain() swaps them): resident too.
    if (config.history.resident) batch_.resize(config.queue_capacity);
    batch_.clear();
    batch_.reserve(config.queue_capacity);
}

void Engine::step(std::int64_t now_ns, std::chrono::nanoseconds wait) {
    if (queue_.drain(batch_, wait)) process(batch_);
    // A clock that has caught up with the data (a replay paused at a sample's time) is
    // reported too: otherwise what that sample raised stays unpublished until data time
    // moves on, and a paused replay never shows the alarm it paused at.
    if (now_ns != kDataDriven) reach(now_ns);
    published_data_time_.store(state_.data_time, std::memory_order_relaxed);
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
        if (!state_.time_started || s.t_ns >= state_.next_tick ||
            (s.signal < state_.stale.size() && state_.stale[s.signal])) {
            // Something time-driven may happen before this sample: report what came
            // before it first, so observers see everything in data order.
            emit(batch.subspan(run_begin, i - run_begin));
            run_begin = i;
            advance_to(s.t_ns);
            if (s.signal < state_.stale.size() && state_.stale[s.signal]) {
                state_.stale[s.signal] = 0;
                model_.set_stale(s.signal, false);
                for (auto* o : observers_) o->on_staleness(s.signal, s.t_ns, false);
            }
        } else if (s.t_ns > state_.data_time) {
            state_.data_time = s.t_ns;
        }
        const auto result = model_.append(s);
        if (result == models::ProcessModel::Append::Ok) {
            state_.newest_t[s.signal] = s.t_ns;
            // Counted as it goes, not once per batch: a checkpoint taken by an observer in
            // the middle of the batch copies the count.
            state_.appended.add(1);
            continue;
        }
        // Refused: keep it out of the observers' view.
        emit(batch.subspan(run_begin, i - run_begin));
        run_begin = i + 1;
        if (result == models::ProcessModel::Append::UnknownSignal)
            state_.unknown_signal.add(1);
        else
            state_.out_of_order.add(1);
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
            state_.unknown_signal.add(end - begin);
        }
        begin = end;
    }
    late_kept_.clear();
    for (std::size_t i = 0; i < run.size(); ++i)
        if (late_in_[i]) late_kept_.push_back(models::without_late_bit(run[i]));
    state_.late.add(late_kept_.size());
    if (late_kept_.empty()) return;
    for (auto* o : observers_) o->on_late_samples(late_kept_);
}

void Engine::reach(std::int64_t t_ns) {
    if (state_.time_started && t_ns < state_.data_time) return;  // behind the data: nothing new
    advance_to(t_ns);
    // Once per data time: a paused replay's clock (or its marks) says the same time
    // again at every step.
    if (state_.data_time == state_.reported_time) return;
    for (auto* o : observers_) o->on_time(state_.data_time);
    state_.reported_time = state_.data_time;
}

void Engine::emit(std::span<const Sample> run) {
    if (run.empty()) return;
    for (auto* o : observers_) o->on_samples(run);
}

void Engine::advance_to(std::int64_t t_ns) {
    if (!state_.time_started) {
        state_.time_started = true;
        state_.data_time = t_ns;
        state_.next_tick = (t_ns / config_.tick_ns + 1) * config_.tick_ns;
        return;
    }
    if (t_ns <= state_.data_time) return;
    // Run the checks at every tick boundary passed, so a late batch gives the same
    // result as samples that trickled in one by one. A jump longer than kMaxTickedGapNs
    // (a source stamping samples years before the wall clock, a log paused for days) is
    // ticked through for that long and then checked once at its end, where whatever fell
    // due later is reported: ticking it all through took minutes to years.
    const std::int64_t ticked_until = state_.data_time + kMaxTickedGapNs;
    while (state_.next_tick <= t_ns) {
        state_.data_time = state_.next_tick;
        check_staleness(state_.next_tick);
        for (auto* o : observers_) o->on_time(state_.next_tick);
        state_.next_tick += config_.tick_ns;
        if (state_.next_tick > ticked_until && state_.next_tick <= t_ns)
            state_.next_tick =
                t_ns / config_.tick_ns * config_.tick_ns;  // the last boundary <= t_ns
    }
    state_.data_time = t_ns;
}

void Engine::check_staleness(std::int64_t t_ns) {
    for (SignalId id = 0; id < stale_after_ns_.size(); ++id) {
        const std::int64_t after = stale_after_ns_[id];
        if (after == 0 || state_.stale[id]) continue;
        const std::int64_t newest = state_.newest_t[id];
        if (newest == std::numeric_limits<std::int64_t>::min()) continue;  // never heard from
        if (t_ns - newest < after) continue;
        state_.stale[id] = 1;
        model_.set_stale(id, true);
        for (auto* o : observers_) o->on_staleness(id, newest + after, true);
    }
}

std::shared_ptr<const Engine::Saved> Engine::save_state(std::int64_t history_ns) const {
    auto saved = std::make_shared<Saved>(Saved{state_, {}});
    // Inside a tick's callbacks (advance_to) next_tick is still that tick; after it, the
    // engine goes on from the next one.
    if (state_.time_started && state_.data_time == state_.next_tick)
        saved->state.next_tick += config_.tick_ns;
    saved->history.resize(model_.size());
    for (SignalId id = 0; id < model_.size(); ++id) {
        auto& samples = saved->history[id];
        model_.history(id).read_window(state_.data_time - history_ns, state_.data_time, samples);
        // The newest sample always: it is the signal's value, and the model refuses samples
        // older than it.
        if (samples.empty())
            if (const auto latest = model_.latest(id)) samples.push_back(*latest);
    }
    return saved;
}

void Engine::restore_state(const Saved& saved) {
    state_ = saved.state;
    for (SignalId id = 0; id < saved.history.size() && id < model_.size(); ++id) {
        for (const Sample& s : saved.history[id]) (void)model_.append(s);
        model_.set_stale(id, state_.stale[id] != 0);
    }
    published_data_time_.store(state_.data_time, std::memory_order_relaxed);
}

EngineStats Engine::stats() const {
    return {queue_.stats(),
            state_.appended.get(),
            state_.unknown_signal.get(),
            state_.out_of_order.get(),
            steps_.load(std::memory_order_relaxed),
            published_data_time_.load(std::memory_order_relaxed)};
}

}  // namespace fovea::runtime
