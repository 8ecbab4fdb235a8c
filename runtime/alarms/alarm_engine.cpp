// The alarm engine's evaluation path: samples, staleness and time in; delays, state
// transitions, journal rows and KPI events out. Operator commands, shelving
// persistence and snapshots are in alarm_engine_commands.cpp.

#include "runtime/alarms/alarm_engine.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "runtime/duration.h"

namespace fovea::runtime::alarms {

using models::Sample;
using models::SignalId;

models::Expected<std::unique_ptr<AlarmEngine>, models::Diagnostics> AlarmEngine::create(
    const std::vector<AlarmConfig>& alarms, const AlarmSettings& settings, double stale_factor,
    const models::SignalRegistry& registry, Options options) {
    auto rules = compile_rules(alarms, registry);
    if (!rules) return models::unexpected(std::move(rules).error());
    std::vector<ShelvedRecord> restored;
    if (settings.shelving_file) {
        auto loaded = load_shelving(*settings.shelving_file);
        if (!loaded) return models::unexpected(std::move(loaded).error());
        models::Diagnostics unknown;
        for (auto& r : *loaded) {
            const bool known = std::any_of(rules->begin(), rules->end(),
                                           [&](const Rule& x) { return x.name == r.alarm; });
            if (known)
                restored.push_back(std::move(r));
            else
                unknown.error(
                    settings.shelving_file->string(), 0, 0,
                    fmt::format(
                        "shelved alarm '{}' is not in the project any more; remove its line "
                        "or the file",
                        r.alarm));
        }
        if (unknown.has_errors()) return models::unexpected(std::move(unknown));
    }
    // A stale alarm also covers a signal that never arrives at all.
    for (auto& rule : *rules)
        if (rule.kind == AlarmKind::Stale && !rule.signal_ids.empty())
            if (const auto period = registry.info(rule.signal_ids.front()).expected_period_ns;
                period > 0)
                rule.silent_after_ns = static_cast<std::int64_t>(
                    std::llround(stale_factor * static_cast<double>(period)));
    return std::make_unique<AlarmEngine>(std::move(*rules), settings, registry.size(),
                                         std::move(restored), options);
}

AlarmEngine::AlarmEngine(std::vector<Rule> rules, const AlarmSettings& settings,
                         std::size_t signal_count, std::vector<ShelvedRecord> restored,
                         Options options)
    : rules_(std::move(rules)),
      settings_(settings),
      options_(options),
      by_signal_(signal_count),
      suppress_by_signal_(signal_count),
      state_{.states = std::vector<RuleState>(rules_.size()),
             .views = std::vector<AlarmView>(rules_.size()),
             .signals = std::vector<detail::SignalState>(signal_count),
             .kpi = KpiTracker(settings, rules_.size()),
             .restored = std::move(restored)} {
    for (std::uint32_t r = 0; r < rules_.size(); ++r) {
        const Rule& rule = rules_[r];
        for (SignalId id : rule.signal_ids) {
            auto& list = by_signal_[id];
            if (std::find(list.begin(), list.end(), r) == list.end()) list.push_back(r);
        }
        for (const auto& c : rule.suppressors) {
            auto& list = suppress_by_signal_[c.signal];
            if (std::find(list.begin(), list.end(), r) == list.end()) list.push_back(r);
        }
        if (!rule.suppressors.empty()) suppressible_.push_back(r);
        if (rule.kind == AlarmKind::RateOfChange)
            state_.states[r].rate.emplace(rule.rate_window_ns);
        state_.views[r].signal =
            rule.signal_ids.empty() ? models::kInvalidSignal : rule.signal_ids.front();
    }
    publish();
}

std::optional<std::uint32_t> AlarmEngine::find(std::string_view name) const {
    for (std::uint32_t r = 0; r < rules_.size(); ++r)
        if (rules_[r].name == name) return r;
    return std::nullopt;
}

// ---- callbacks ------------------------------------------------------------------

void AlarmEngine::on_samples(std::span<const Sample> samples) {
    for (const Sample& s : samples) sample(s);
}

void AlarmEngine::sample(const Sample& s) {
    if (!state_.started) start(s.t_ns);
    advance_to(s.t_ns);
    if (s.signal >= state_.signals.size()) return;  // the engine never emits these
    detail::SignalState& in = state_.signals[s.signal];
    in.value = s.value;
    in.quality = s.quality;
    in.t_ns = s.t_ns;
    in.seen = true;
    in.never_heard = false;
    const bool usable = !s.quality.is_bad() && !std::isnan(s.value);
    auto visit = [&](std::uint32_t r) {
        RuleState& st = state_.states[r];
        if (st.rate && usable && rules_[r].signal_ids.front() == s.signal)
            st.rate->push(s.t_ns, s.value);
        evaluate(r, s.t_ns);
    };
    if (options_.index_by_signal) {
        for (std::uint32_t r : by_signal_[s.signal]) visit(r);
        for (std::uint32_t r : suppress_by_signal_[s.signal]) evaluate_suppression(r, s.t_ns);
    } else {
        for (std::uint32_t r = 0; r < rules_.size(); ++r) visit(r);
        for (std::uint32_t r : suppressible_) evaluate_suppression(r, s.t_ns);
    }
}

void AlarmEngine::on_staleness(SignalId signal, std::int64_t t_ns, bool stale) {
    if (!state_.started) start(t_ns);
    advance_to(t_ns);
    if (signal >= state_.signals.size()) return;
    state_.signals[signal].stale = stale;
    for (std::uint32_t r : by_signal_[signal]) evaluate(r, t_ns);
}

void AlarmEngine::on_time(std::int64_t t_ns) {
    if (!state_.started) start(t_ns);
    advance_to(t_ns);
    drain_requests();
    if (state_.dirty) publish();
}

void AlarmEngine::start(std::int64_t t_ns) {
    state_.started = true;
    state_.now = t_ns;
    state_.kpi.observe(t_ns);
    for (std::uint32_t r = 0; r < rules_.size(); ++r)
        if (rules_[r].out_of_service)
            fire(r, AlarmEvent::RemoveFromService, t_ns, "out_of_service in the project file");
    restore_shelving(t_ns);
    for (std::uint32_t r = 0; r < rules_.size(); ++r)
        if (rules_[r].silent_after_ns > 0)
            schedule(r, NeverHeard, t_ns + rules_[r].silent_after_ns);
}

// ---- time -----------------------------------------------------------------------

void AlarmEngine::advance_to(std::int64_t t_ns) {
    for (;;) {
        const std::int64_t timer_t =
            state_.timers.empty() ? KpiTracker::kNever : state_.timers.top().deadline;
        const std::int64_t kpi_t = state_.kpi.next_expiry();
        const std::int64_t next = std::min(timer_t, kpi_t);
        if (next > t_ns) break;
        state_.now = std::max(state_.now, next);
        if (kpi_t <= timer_t) {
            state_.kpi.advance(kpi_t, kpi_events_);
            handle_kpi_events();
            continue;
        }
        const Timer timer = state_.timers.top();
        state_.timers.pop();
        RuleState& st = state_.states[timer.rule];
        if (!st.armed[timer.kind] || st.generation[timer.kind] != timer.generation)
            continue;  // cancelled
        st.armed[timer.kind] = false;
        on_timer(timer);
    }
    state_.now = std::max(state_.now, t_ns);
    state_.kpi.observe(state_.now);
}

void AlarmEngine::schedule(std::uint32_t rule, TimerKind kind, std::int64_t deadline) {
    RuleState& st = state_.states[rule];
    st.armed[kind] = true;
    state_.timers.push({deadline, rule, kind, ++st.generation[kind]});
}

void AlarmEngine::cancel(std::uint32_t rule, TimerKind kind) {
    RuleState& st = state_.states[rule];
    if (!st.armed[kind]) return;
    st.armed[kind] = false;
    ++st.generation[kind];  // the queued entry is skipped when it comes up
}

void AlarmEngine::on_timer(const Timer& timer) {
    const std::uint32_t r = timer.rule;
    RuleState& st = state_.states[r];
    switch (timer.kind) {
        case OnDelay:
            fire(r, AlarmEvent::Activate, timer.deadline);
            break;
        case OffDelay:
            fire(r, AlarmEvent::Clear, timer.deadline);
            break;
        case RealarmTimer:
            if (st.status.state() == AlarmState::Acknowledged)
                fire(r, AlarmEvent::Realarm, timer.deadline,
                     fmt::format("still active {} after acknowledgement",
                                 runtime::format_duration(rules_[r].realarm_ns)));
            break;
        case ShelveExpiry:
            if (st.status.shelve == ShelveKind::Timed)
                fire(r, AlarmEvent::ShelveExpired, timer.deadline, "shelving time over");
            break;
        case NeverHeard:
            if (auto& in = state_.signals[rules_[r].signal_ids.front()]; !in.seen) {
                in.never_heard = true;
                evaluate(r, timer.deadline);
            }
            break;
        case SuppressRelease:
            if (st.status.suppressed && !st.suppress_condition)
                fire(r, AlarmEvent::Unsuppress, timer.deadline,
                     fmt::format("design condition ended {} ago",
                                 runtime::format_duration(rules_[r].suppress_hold_ns)));
            break;
        default:
            break;
    }
}

// ---- evaluation -----------------------------------------------------------------

void AlarmEngine::evaluate(std::uint32_t r, std::int64_t t_ns) {
    const Rule& rule = rules_[r];
    RuleState& st = state_.states[r];
    AlarmView& view = state_.views[r];
    const detail::Detection d =
        detail::detect(rule, st.status.active, state_.signals, st.rate ? &*st.rate : nullptr);
    view.value = d.value;
    view.quality = d.quality;
    view.signal = d.signal;
    if (d.questionable != view.questionable) {
        view.questionable = d.questionable;
        state_.dirty = true;
        if (st.status.active || st.status.state() != AlarmState::Normal)
            journal_marker(
                r, d.questionable ? JournalEvent::Questionable : JournalEvent::QualityGood, t_ns);
    }
    if (d.verdict == detail::Verdict::Hold) {
        // Nothing usable: neither raise nor clear, and restart any delay afresh later.
        cancel(r, OnDelay);
        cancel(r, OffDelay);
        return;
    }
    const bool want = d.verdict == detail::Verdict::Active;
    if (st.restored_one_shot_active) {
        st.restored_one_shot_active = false;
        if (!want && st.status.shelve == ShelveKind::OneShot)
            fire(r, AlarmEvent::ShelveExpired, t_ns,
                 "returned to normal while fovea was not running");
    }
    if (want == st.status.active) {
        cancel(r, want ? OffDelay : OnDelay);
        return;
    }
    const TimerKind delay = want ? OnDelay : OffDelay;
    const std::int64_t delay_ns = want ? rule.on_delay_ns : rule.off_delay_ns;
    if (delay_ns == 0)
        fire(r, want ? AlarmEvent::Activate : AlarmEvent::Clear, t_ns);
    else if (!st.armed[delay])
        schedule(r, delay, t_ns + delay_ns);
}

void AlarmEngine::evaluate_suppression(std::uint32_t r, std::int64_t t_ns) {
    const Rule& rule = rules_[r];
    RuleState& st = state_.states[r];
    bool holds = false;
    for (const auto& c : rule.suppressors) {
        const detail::SignalState& in = state_.signals[c.signal];
        if (!in.seen) continue;
        // A Bad input says nothing about the design condition: keep what we had.
        if (in.quality.is_bad() || std::isnan(in.value)) return;
        holds = holds || c.condition.holds(in.value);
    }
    st.suppress_condition = holds;
    if (holds) {
        cancel(r, SuppressRelease);
        if (!st.status.suppressed) fire(r, AlarmEvent::Suppress, t_ns);
        return;
    }
    if (!st.status.suppressed || st.armed[SuppressRelease]) return;
    if (rule.suppress_hold_ns == 0)
        fire(r, AlarmEvent::Unsuppress, t_ns);
    else
        schedule(r, SuppressRelease, t_ns + rule.suppress_hold_ns);
}

// ---- transitions ----------------------------------------------------------------

Transition AlarmEngine::fire(std::uint32_t r, AlarmEvent event, std::int64_t t_ns,
                             std::string note) {
    RuleState& st = state_.states[r];
    const ShelveKind shelve_before = st.status.shelve;
    const Transition tr = alarms::apply(st.status, event);
    if (!tr.accepted) return tr;
    AlarmView& view = state_.views[r];
    view.state = st.status.state();
    view.active = st.status.active;
    view.shelve = st.status.shelve;
    view.suppressed = st.status.suppressed;
    view.out_of_service = st.status.out_of_service;
    if (tr.to != tr.from) {
        view.previous_state = tr.from;
        view.since_ns = t_ns;
    }
    if (event == AlarmEvent::Activate) {
        ++view.activations;
        view.activated_ns = t_ns;
    } else if (event == AlarmEvent::Clear) {
        view.cleared_ns = t_ns;
    }
    // An activation carries the rule's message, and says when the operator was not told.
    if (event == AlarmEvent::Activate && note.empty()) {
        const std::string& message = rules_[r].message;
        note = !st.status.hidden() ? message
               : message.empty()
                   ? fmt::format("not annunciated: {}", to_string(tr.to))
                   : fmt::format("not annunciated: {}: {}", to_string(tr.to), message);
    }
    journal({t_ns, r, view.signal, tr.from, tr.to, journal_event(event), view.value, view.quality,
             rules_[r].priority, std::move(note)});
    after_transition(r, tr, event, t_ns);
    if (shelve_before != st.status.shelve) {
        if (st.status.shelve == ShelveKind::None) {
            cancel(r, ShelveExpiry);
            view.shelved_until_ns = 0;
            view.operator_note.clear();
        }
        persist_shelving();
    }
    state_.dirty = true;
    return tr;
}

void AlarmEngine::after_transition(std::uint32_t r, const Transition& tr, AlarmEvent event,
                                   std::int64_t t_ns) {
    (void)event;
    const Rule& rule = rules_[r];
    if (tr.to == AlarmState::Acknowledged && tr.from != AlarmState::Acknowledged &&
        rule.realarm_ns > 0)
        schedule(r, RealarmTimer, t_ns + rule.realarm_ns);
    else if (tr.to != AlarmState::Acknowledged)
        cancel(r, RealarmTimer);
    // An annunciation: the operator is asked to look (EEMUA 191 counts these).
    if (tr.to == AlarmState::Unacknowledged && tr.from != AlarmState::Unacknowledged) {
        ++state_.views[r].annunciations;
        state_.kpi.annunciated(r, t_ns, kpi_events_);
        handle_kpi_events();
    }
}

void AlarmEngine::handle_kpi_events() {
    // By index: journaling (listeners only write) never adds KPI events, but stay safe.
    for (std::size_t i = 0; i < kpi_events_.size(); ++i) {
        const KpiEvent e = kpi_events_[i];
        switch (e.kind) {
            case KpiEvent::Kind::FloodStart:
            case KpiEvent::Kind::FloodEnd: {
                JournalEntry row;
                row.t_ns = e.t_ns;
                row.event = e.kind == KpiEvent::Kind::FloodStart ? JournalEvent::FloodStart
                                                                 : JournalEvent::FloodEnd;
                row.value = e.count;
                row.note = e.kind == KpiEvent::Kind::FloodStart
                               ? fmt::format("more than {} alarms in {}", settings_.flood_start,
                                             runtime::format_duration(settings_.kpi_window_ns))
                               : fmt::format("fewer than {} alarms in {}", settings_.flood_end,
                                             runtime::format_duration(settings_.kpi_window_ns));
                journal(row);
                const std::uint32_t first_out = state_.kpi.view(e.t_ns).first_out_rule;
                if (e.kind == KpiEvent::Kind::FloodEnd && first_out != kNoRule)
                    state_.views[first_out].first_out = false;
                break;
            }
            case KpiEvent::Kind::FirstOut:
                state_.views[e.rule].first_out = true;
                journal_marker(e.rule, JournalEvent::FirstOut, e.t_ns,
                               fmt::format("first alarm of the flood ({} in the window)", e.count));
                break;
            case KpiEvent::Kind::ChatterStart:
                state_.views[e.rule].chattering = true;
                break;
            case KpiEvent::Kind::ChatterEnd:
                state_.views[e.rule].chattering = false;
                break;
        }
        state_.dirty = true;
    }
    kpi_events_.clear();
}

void AlarmEngine::journal_marker(std::uint32_t r, JournalEvent event, std::int64_t t_ns,
                                 std::string note) {
    const AlarmView& v = state_.views[r];
    journal({t_ns, r, v.signal, v.state, v.state, event, v.value, v.quality, rules_[r].priority,
             std::move(note)});
}

void AlarmEngine::journal(const JournalEntry& entry) {
    for (auto* l : listeners_) l->on_journal(entry);
}

}  // namespace fovea::runtime::alarms
