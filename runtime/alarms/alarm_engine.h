#pragma once
// The alarm engine: evaluates every [[alarm]] rule on every sample of the signals it
// watches (none skipped), times on/off delays, re-alarm, shelving and suppression hold
// from data time alone, runs the ISA-18.2 state model per alarm, journals every
// event, tracks EEMUA 191 KPIs, and publishes an immutable snapshot for the GUI.
//
// Determinism: it reads no clock. Every time-driven event (a delay running out, a
// timed shelving ending, an alarm leaving a KPI window) is stamped with the exact data
// time it was due and processed before any sample of a later time, so the journal is
// the same however the engine batched the samples, at any replay speed.
//
// Quality: a Bad input (or a value that is not a number) neither raises nor clears a
// value rule; the alarm keeps its condition and is marked questionable, as it is while
// any input is Uncertain or overdue.
//
// Thread contract:
//  - EngineObserver callbacks, add_listener(), apply(), views(), kpis() and publish():
//    the engine thread only (or the owner, before the engine thread starts or after it
//    has stopped);
//  - request(), snapshot(), rules() and find(): any thread. request() only appends to
//    a small queue under its own mutex; the engine drains it at its next tick, so the
//    GUI never waits for the engine and the engine never waits for the GUI.

#ifdef FOVEA_SESSION_VIEW_ONLY
// The window's sources are compiled with this: they read a session through
// runtime/session_view.h, never the alarm engine itself (issue #19).
#error \
    "widgets read a session through runtime/session_view.h, not through runtime/alarms/alarm_engine.h"
#endif

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <queue>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "models/signal_registry.h"
#include "runtime/alarms/alarm_state.h"
#include "runtime/alarms/detail/detector.h"
#include "runtime/alarms/journal.h"
#include "runtime/alarms/kpi.h"
#include "runtime/alarms/rule.h"
#include "runtime/alarms/shelving_store.h"
#include "runtime/alarms/snapshot.h"
#include "runtime/engine.h"
#include "runtime/snapshot_slot.h"

namespace fovea::runtime::alarms {

struct AlarmEngineOptions {
    // false: evaluate every rule on every sample (the naive baseline the benchmark
    // compares with; the journal is the same).
    bool index_by_signal = true;
};

class AlarmEngine final : public runtime::EngineObserver {
  public:
    using Options = AlarmEngineOptions;

    // Compiles a project's rules against the registry and loads the shelving file.
    // `stale_factor` is [project] stale_factor: a stale alarm also covers a signal that
    // never arrives, after this many expected periods.
    static models::Expected<std::unique_ptr<AlarmEngine>, models::Diagnostics> create(
        const std::vector<AlarmConfig>& alarms, const AlarmSettings& settings, double stale_factor,
        const models::SignalRegistry& registry, Options options = {});

    AlarmEngine(std::vector<Rule> rules, const AlarmSettings& settings, std::size_t signal_count,
                std::vector<ShelvedRecord> restored, Options options = {});
    AlarmEngine(const AlarmEngine&) = delete;
    AlarmEngine& operator=(const AlarmEngine&) = delete;

    // EngineObserver (engine thread).
    void on_samples(std::span<const models::Sample> samples) override;
    void on_staleness(models::SignalId signal, std::int64_t t_ns, bool stale) override;
    void on_time(std::int64_t t_ns) override;

    // Engine thread.
    void add_listener(JournalListener& listener) { listeners_.push_back(&listener); }
    // Hands a row to every listener, in processing order: the alarms' own, and rows of no
    // alarm such as late data (runtime/late_data_journal.h).
    void journal(const JournalEntry& entry);
    struct CommandResult {
        bool accepted = false;
        std::string message;  // why not, naming the alarm
    };
    // Applies an operator command now, at data time t_ns (which must not be earlier than
    // the data time already processed). request() ends up here.
    CommandResult apply(const OperatorCommand& command, std::int64_t t_ns);
    const std::vector<AlarmView>& views() const { return state_.views; }
    const KpiTracker& kpis() const { return state_.kpi; }
    std::int64_t data_time() const { return state_.now; }
    void publish();
    // Everything the further journal and snapshots depend on, kept in one struct (State,
    // private) so a checkpoint (runtime/checkpoint.h) copies it whole and a member added later
    // cannot be forgotten; with it the snapshot as published. restore_state() on an engine
    // of the same rules that has seen nothing. Listeners and queued requests are not state:
    // the restoring engine keeps its own.
    struct Saved;
    std::shared_ptr<const Saved> save_state() const;
    void restore_state(const Saved& saved);

    // Any thread.
    void request(OperatorCommand command);
    std::shared_ptr<const AlarmSnapshot> snapshot() const { return snapshot_.load(); }
    const std::vector<Rule>& rules() const { return rules_; }
    std::optional<std::uint32_t> find(std::string_view name) const;

  private:
    enum TimerKind : std::uint8_t {
        OnDelay,
        OffDelay,
        RealarmTimer,
        ShelveExpiry,
        SuppressRelease,
        NeverHeard,
        kTimerKinds
    };
    struct Timer {
        std::int64_t deadline;
        std::uint32_t rule;
        TimerKind kind;
        std::uint32_t generation;
        bool operator>(const Timer& o) const {
            if (deadline != o.deadline) return deadline > o.deadline;
            if (rule != o.rule) return rule > o.rule;
            return kind > o.kind;
        }
        // Boost.Serialization (runtime/checkpoint_file.cpp), every member.
        template <class Archive>
        void serialize(Archive& ar, unsigned) {
            ar& deadline& rule& kind& generation;
        }
    };
    // Engine-side state of one alarm beyond what AlarmView shows.
    struct RuleState {
        AlarmStatus status;
        std::array<std::uint32_t, kTimerKinds> generation{};
        std::array<bool, kTimerKinds> armed{};
        std::optional<detail::RateHistory> rate;
        bool suppress_condition = false;
        bool restored_one_shot_active = false;
        std::int64_t shelved_at_ns = 0;
        std::string shelve_user, shelve_reason;
        template <class Archive>
        void serialize(Archive& ar, unsigned) {
            ar& status& generation& armed& rate& suppress_condition& restored_one_shot_active&
                shelved_at_ns& shelve_user& shelve_reason;
        }
    };

    // The engine's mutable state, in one struct: a checkpoint copies it whole.
    struct State {
        std::vector<RuleState> states;  // ISA-18.2 status, armed timers, rate history, shelving
        std::vector<AlarmView> views;
        std::vector<detail::SignalState> signals;
        std::priority_queue<Timer, std::vector<Timer>, std::greater<>> timers;
        KpiTracker kpi;
        std::vector<ShelvedRecord> restored;  // shelving from the file, applied at the start
        bool started = false;
        std::int64_t now = 0;
        bool dirty = true;
        std::uint64_t sequence = 0;
        std::uint64_t commands_applied = 0, commands_rejected = 0, shelving_errors = 0;
        std::string last_rejection, last_shelving_error;
        // A checkpoint file's (runtime/checkpoint_file.cpp): every member, in this order.
        template <class Archive>
        void serialize(Archive& ar, unsigned) {
            ar& states& views& signals& timers& kpi& restored& started& now& dirty& sequence&
                commands_applied& commands_rejected& shelving_errors& last_rejection&
                    last_shelving_error;
        }
    };

    void start(std::int64_t t_ns);
    void advance_to(std::int64_t t_ns);
    void on_timer(const Timer& timer);
    void sample(const models::Sample& s);
    void evaluate(std::uint32_t rule, std::int64_t t_ns);
    void evaluate_suppression(std::uint32_t rule, std::int64_t t_ns);
    Transition fire(std::uint32_t rule, AlarmEvent event, std::int64_t t_ns, std::string note = {});
    void after_transition(std::uint32_t rule, const Transition& tr, AlarmEvent event,
                          std::int64_t t_ns);
    void handle_kpi_events();
    void schedule(std::uint32_t rule, TimerKind kind, std::int64_t deadline);
    void cancel(std::uint32_t rule, TimerKind kind);
    void journal_marker(std::uint32_t rule, JournalEvent event, std::int64_t t_ns,
                        std::string note = {});
    void drain_requests();
    void restore_shelving(std::int64_t t_ns);
    void persist_shelving();

    std::vector<Rule> rules_;
    AlarmSettings settings_;
    Options options_;
    std::vector<std::vector<std::uint32_t>> by_signal_;           // rules that watch the signal
    std::vector<std::vector<std::uint32_t>> suppress_by_signal_;  // rules it can suppress
    std::vector<std::uint32_t> suppressible_;                     // rules with suppress_when
    std::vector<KpiEvent> kpi_events_;  // scratch: what the KPI tracker reported, handled at once
    std::vector<JournalListener*> listeners_;

    State state_;  // engine thread

    mutable std::mutex requests_mutex_;
    std::vector<OperatorCommand> requests_;  // guarded by requests_mutex_
    std::vector<OperatorCommand> draining_;  // engine thread's own
    runtime::SnapshotSlot<AlarmSnapshot> snapshot_;
};

struct AlarmEngine::Saved {
    State state;
    std::shared_ptr<const AlarmSnapshot> snapshot;  // as published: the same sequence
};

}  // namespace fovea::runtime::alarms
