#pragma once
// The engine: the single writer of the process model. It drains the ingest queue in
// order, appends to the rings, tracks data time and staleness, and tells its observers
// (alarm engine, recorder, sample writer) about every sample, none skipped.
// A sample that arrived late (models/late_sample.h: store and forward) is not live: it
// goes into its ring's past in time order (one merge per signal per run of late samples
// in a drained batch, so a backlog costs no memmove per sample), moves neither data time
// nor staleness, and is reported through on_late_samples() only, in its place among the
// live samples, which the alarm engine does not take: no alarm is raised, cleared or
// timed in the past.
// Thread contract: step() and add_observer() on the engine thread only (or before it
// starts); sink(), model() readers and stats() from any thread.

#ifdef FOVEA_SESSION_VIEW_ONLY
// The window's sources are compiled with this: they read a session through
// runtime/session_view.h, never the engine itself (issue #19).
#error "widgets read a session through runtime/session_view.h, not through runtime/engine.h"
#endif

#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "models/process_model.h"
#include "models/sample.h"
#include "models/signal_registry.h"
#include "runtime/detail/relaxed_counter.h"
#include "runtime/engine_stats.h"
#include "runtime/ingest_queue.h"

namespace fovea::runtime {

struct EngineConfig {
    // A periodic signal turns stale when no update came for stale_factor × its period.
    double stale_factor = 3.0;
    // Time-driven checks (staleness, later alarm delays) run each time data time
    // crosses a multiple of this tick; results are stamped with their exact time.
    std::int64_t tick_ns = 10'000'000;
    std::size_t queue_capacity = std::size_t{1} << 20;
    models::HistoryPolicy history;
};

// Engine-thread callbacks, in data order. A sample's staleness change is reported
// before the sample itself.
class EngineObserver {
  public:
    virtual ~EngineObserver() = default;
    virtual void on_samples(std::span<const models::Sample> samples) { (void)samples; }
    // stale: t_ns is when the update was due; fresh again: t_ns is the new sample's time.
    virtual void on_staleness(models::SignalId signal, std::int64_t t_ns, bool stale) {
        (void)signal, (void)t_ns, (void)stale;
    }
    // Data time reached t_ns (a tick boundary, or `now` of a step).
    virtual void on_time(std::int64_t t_ns) { (void)t_ns; }
    // Samples that arrived late, once they are in the histories (those a history already
    // had left out), in the order they arrived, between the live samples they came with.
    virtual void on_late_samples(std::span<const models::Sample> samples) { (void)samples; }
};

class Engine {
  public:
    Engine(const models::SignalRegistry& registry, const EngineConfig& config);
    Engine(const Engine&) = delete;
    Engine& operator=(const Engine&) = delete;

    models::SampleSink& sink() { return queue_; }
    IngestQueue& queue() { return queue_; }
    void add_observer(EngineObserver& observer) { observers_.push_back(&observer); }

    // Processes everything pending (waiting up to `wait` for the first sample), then
    // advances data time to `now_ns` unless it is kDataDriven. Deterministic: the same
    // samples and the same `now` values give the same model and the same callbacks,
    // however the samples were split into batches.
    void step(std::int64_t now_ns, std::chrono::nanoseconds wait = std::chrono::nanoseconds{0});

    const models::ProcessModel& model() const { return model_; }
    EngineStats stats() const;
    // Late samples that went into the histories (any thread).
    std::uint64_t late_samples() const { return state_.late.get(); }
    // Newest data time seen (engine thread; others read stats().data_time_ns).
    std::int64_t data_time() const { return state_.data_time; }

    // What the engine's further output depends on besides the model's rings: data time and
    // the next tick, staleness and the counters. The engine keeps it in one struct, so a
    // checkpoint copies it whole and a member added later cannot be forgotten.
    struct State {
        std::vector<std::int64_t> newest_t;  // per signal; the lowest: never heard from
        std::vector<char> stale;             // per signal, the engine's own copy of the flags
        bool time_started = false;
        std::int64_t data_time = 0;
        std::int64_t next_tick = 0;
        // The data time step() last told the observers about (none yet: the lowest).
        std::int64_t reported_time = std::numeric_limits<std::int64_t>::min();
        detail::RelaxedCounter appended, unknown_signal, out_of_order, late;
        // A checkpoint file's (runtime/checkpoint_file.cpp): every member, in this order.
        template <class Archive>
        void serialize(Archive& ar, unsigned) {
            ar& newest_t& stale& time_started& data_time& next_tick& reported_time& appended&
                unknown_signal& out_of_order& late;
        }
    };
    // A checkpoint's copy (runtime/checkpoint.h): the state, and each signal's samples within
    // `history_ns` before data time. Engine thread: from an observer's on_time() at a tick
    // boundary (the state is the one after that tick), or between steps.
    struct Saved {
        State state;
        std::vector<std::vector<models::Sample>> history;  // per signal, oldest first
    };
    std::shared_ptr<const Saved> save_state(std::int64_t history_ns) const;
    // On a fresh engine of the same registry and config that has processed nothing.
    void restore_state(const Saved& saved);

  private:
    void process(std::span<const models::Sample> batch);
    void advance_to(std::int64_t t_ns);
    // Data time is t_ns (the clock, or a source's kDataTimeMark; a time behind the data is
    // ignored): advance to it and tell the observers, once per time.
    void reach(std::int64_t t_ns);
    void check_staleness(std::int64_t t_ns);
    void emit(std::span<const models::Sample> run);
    // Inserts a run of late samples into the histories and reports them.
    void insert_late(std::span<const models::Sample> run);

    const models::SignalRegistry& registry_;
    const EngineConfig config_;
    IngestQueue queue_;
    models::ProcessModel model_;
    std::vector<EngineObserver*> observers_;
    std::vector<models::Sample> batch_;
    // insert_late()'s: arrival positions by (signal, time), the run in that order, what
    // each merge took, which arrivals went in, and those.
    std::vector<std::uint32_t> late_order_;
    std::vector<models::Sample> late_sorted_, late_kept_;
    std::vector<std::size_t> late_taken_;
    std::vector<char> late_in_;
    // Per signal: how long without an update makes it stale (0: never).
    std::vector<std::int64_t> stale_after_ns_;
    State state_;  // engine thread; its counters also from any thread
    // Not state: how often step() ran, and data time as the other threads read it.
    std::atomic<std::uint64_t> steps_{0};
    std::atomic<std::int64_t> published_data_time_{0};
};

}  // namespace fovea::runtime
