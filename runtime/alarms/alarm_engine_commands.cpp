// The alarm engine's operator side: commands (queued from the GUI thread, applied on
// the engine thread), shelving persistence, and the published snapshot.

#include <tuple>

#include <fmt/format.h>

#include "runtime/alarms/alarm_engine.h"
#include "runtime/duration.h"

namespace fovea::runtime::alarms {

namespace {

std::string_view verb(OperatorCommand::Action a) {
    switch (a) {
        case OperatorCommand::Action::Acknowledge:
            return "acknowledge";
        case OperatorCommand::Action::ShelveOneShot:
            return "shelve (one-shot)";
        case OperatorCommand::Action::ShelveTimed:
            return "shelve";
        case OperatorCommand::Action::Unshelve:
            return "unshelve";
        case OperatorCommand::Action::RemoveFromService:
            return "remove from service";
        case OperatorCommand::Action::ReturnToService:
            return "return to service";
    }
    return "?";
}

AlarmEvent event_of(OperatorCommand::Action a) {
    switch (a) {
        case OperatorCommand::Action::Acknowledge:
            return AlarmEvent::Acknowledge;
        case OperatorCommand::Action::ShelveOneShot:
            return AlarmEvent::ShelveOneShot;
        case OperatorCommand::Action::ShelveTimed:
            return AlarmEvent::ShelveTimed;
        case OperatorCommand::Action::Unshelve:
            return AlarmEvent::Unshelve;
        case OperatorCommand::Action::RemoveFromService:
            return AlarmEvent::RemoveFromService;
        case OperatorCommand::Action::ReturnToService:
            return AlarmEvent::ReturnToService;
    }
    return AlarmEvent::Acknowledge;
}

// "anna: sensor replaced" (who and why, as the journal's note shows it).
std::string note_of(const OperatorCommand& c) {
    std::string note = c.user.empty() ? std::string("operator") : c.user;
    if (c.action == OperatorCommand::Action::ShelveTimed)
        note += fmt::format(" for {}", runtime::format_duration(c.duration_ns));
    if (!c.reason.empty()) note += ": " + c.reason;
    return note;
}

}  // namespace

void AlarmEngine::request(OperatorCommand command) {
    std::lock_guard lock(requests_mutex_);
    requests_.push_back(std::move(command));
}

void AlarmEngine::drain_requests() {
    {
        std::lock_guard lock(requests_mutex_);
        if (requests_.empty()) return;
        draining_.swap(requests_);
    }
    for (const auto& c : draining_) apply(c, state_.now);
    draining_.clear();
}

AlarmEngine::CommandResult AlarmEngine::apply(const OperatorCommand& c, std::int64_t t_ns) {
    if (!state_.started) start(t_ns);
    advance_to(t_ns);
    auto reject = [&](std::string why) {
        ++state_.commands_rejected;
        state_.last_rejection = fmt::format("{}: cannot {}: {}", c.alarm, verb(c.action), why);
        state_.dirty = true;
        return CommandResult{false, state_.last_rejection};
    };
    const auto r = find(c.alarm);
    if (!r) return reject("no alarm has this name");
    const bool needs_reason = c.action == OperatorCommand::Action::ShelveOneShot ||
                              c.action == OperatorCommand::Action::ShelveTimed ||
                              c.action == OperatorCommand::Action::RemoveFromService;
    // ISA-18.2: shelving and removal from service are recorded with their reason.
    if (needs_reason && c.reason.empty()) return reject("give a reason");
    if (c.action == OperatorCommand::Action::ShelveTimed &&
        (c.duration_ns <= 0 || c.duration_ns > settings_.max_shelve_ns))
        return reject(
            fmt::format("the shelving time must be above zero and at most {} ([alarms] max_shelve)",
                        runtime::format_duration(settings_.max_shelve_ns)));
    RuleState& st = state_.states[*r];
    const bool shelving = c.action == OperatorCommand::Action::ShelveOneShot ||
                          c.action == OperatorCommand::Action::ShelveTimed;
    const auto kept = std::make_tuple(st.shelved_at_ns, st.shelve_user, st.shelve_reason,
                                      state_.views[*r].shelved_until_ns);
    if (shelving) {
        // Set before the transition, so the record persisted with it is complete.
        st.shelved_at_ns = state_.now;
        st.shelve_user = c.user;
        st.shelve_reason = c.reason;
        state_.views[*r].shelved_until_ns =
            c.action == OperatorCommand::Action::ShelveTimed ? state_.now + c.duration_ns : 0;
    }
    const Transition tr = fire(*r, event_of(c.action), state_.now, note_of(c));
    if (!tr.accepted) {
        if (shelving)
            std::tie(st.shelved_at_ns, st.shelve_user, st.shelve_reason,
                     state_.views[*r].shelved_until_ns) = kept;
        return reject(std::string(tr.rejection));
    }
    if (c.action == OperatorCommand::Action::ShelveTimed)
        schedule(*r, ShelveExpiry, state_.now + c.duration_ns);
    if (needs_reason) state_.views[*r].operator_note = note_of(c);
    ++state_.commands_applied;
    return {true, {}};
}

// ---- shelving persistence -------------------------------------------------------

void AlarmEngine::restore_shelving(std::int64_t t_ns) {
    std::vector<ShelvedRecord> restored;
    restored.swap(state_.restored);
    const std::string from =
        settings_.shelving_file ? settings_.shelving_file->filename().string() : "";
    for (const auto& rec : restored) {
        const auto r = find(rec.alarm);
        if (!r) continue;  // create() refused files naming unknown alarms
        RuleState& st = state_.states[*r];
        st.shelved_at_ns = rec.shelved_at_ns;
        st.shelve_user = rec.user;
        st.shelve_reason = rec.reason;
        const std::string note =
            fmt::format("restored from {}: {}{}", from, rec.user.empty() ? "operator" : rec.user,
                        rec.reason.empty() ? "" : ": " + rec.reason);
        state_.views[*r].operator_note = note;
        if (rec.kind == ShelveKind::OneShot) {
            fire(*r, AlarmEvent::ShelveOneShot, t_ns, note);
            st.restored_one_shot_active = rec.active;
            continue;
        }
        state_.views[*r].shelved_until_ns = rec.until_ns;
        fire(*r, AlarmEvent::ShelveTimed, t_ns, note);
        if (rec.until_ns <= t_ns)
            fire(*r, AlarmEvent::ShelveExpired, t_ns,
                 "the shelving time ran out while fovea was not running");
        else
            schedule(*r, ShelveExpiry, rec.until_ns);
    }
}

void AlarmEngine::persist_shelving() {
    if (!settings_.shelving_file) return;
    std::vector<ShelvedRecord> records;
    for (std::uint32_t r = 0; r < rules_.size(); ++r) {
        const RuleState& st = state_.states[r];
        if (st.status.shelve == ShelveKind::None) continue;
        records.push_back({rules_[r].name, st.status.shelve, state_.views[r].shelved_until_ns,
                           st.status.active, st.shelved_at_ns, st.shelve_user, st.shelve_reason});
    }
    auto error = save_shelving(*settings_.shelving_file, records);
    if (!error.empty()) {
        ++state_.shelving_errors;
        state_.last_shelving_error = std::move(error);
        state_.dirty = true;
    }
}

// ---- snapshot -------------------------------------------------------------------

void AlarmEngine::publish() {
    auto s = std::make_shared<AlarmSnapshot>();
    s->t_ns = state_.now;
    s->sequence = ++state_.sequence;
    s->alarms = state_.views;
    s->kpis = state_.kpi.view(state_.now);
    for (const auto& v : state_.views) {
        if (v.state != AlarmState::Unacknowledged && v.state != AlarmState::Acknowledged) continue;
        ++s->standing;
        if (v.activated_ns >= 0 && state_.now - v.activated_ns >= settings_.standing_after_ns)
            ++s->long_standing;
    }
    s->commands_applied = state_.commands_applied;
    s->commands_rejected = state_.commands_rejected;
    s->last_rejection = state_.last_rejection;
    s->shelving_write_errors = state_.shelving_errors;
    s->last_shelving_error = state_.last_shelving_error;
    snapshot_.store(std::move(s));
    state_.dirty = false;
}

}  // namespace fovea::runtime::alarms
