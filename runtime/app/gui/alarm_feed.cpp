#include "runtime/app/gui/alarm_feed.h"

#include "runtime/app/gui/alarm_style.h"

namespace fovea::runtime::app::gui {

using Action = alarms::OperatorCommand::Action;

namespace {

std::uint64_t processed(const alarms::AlarmSnapshot& s) {
    return s.commands_applied + s.commands_rejected;
}

}  // namespace

AlarmFeed::AlarmFeed(runtime::SessionView& session, QObject* parent)
    : QObject(parent), session_(&session) {
    const QString user = qEnvironmentVariable("USER");
    operator_ = user.isEmpty() ? QStringLiteral("operator") : user;
    take_first_snapshot();
}

void AlarmFeed::set_session(runtime::SessionView& session) {
    session_ = &session;
    pending_.clear();
    take_first_snapshot();
    new_session_ = true;  // the widgets redraw at the next update even if nothing changes
}

void AlarmFeed::take_first_snapshot() {
    snapshot_ = session_->alarm_snapshot();
    if (!snapshot_) {  // the engine publishes when it is made; stay safe without one
        auto empty = std::make_shared<alarms::AlarmSnapshot>();
        empty->alarms.resize(rules().size());
        snapshot_ = std::move(empty);
    }
    // Tickets count from here: what this session processed before is not ours.
    sent_at_start_ = sent_;
    processed_at_start_ = processed(*snapshot_);
    now_ns_ = snapshot_->t_ns;
}

void AlarmFeed::update(std::int64_t data_time_ns) {
    auto latest = session_->alarm_snapshot();
    changed_ = new_session_ || (latest && latest != snapshot_);
    new_session_ = false;
    if (latest) snapshot_ = std::move(latest);
    now_ns_ = std::max(data_time_ns, snapshot_->t_ns);
    const std::uint64_t done =
        processed(*snapshot_) - std::min(processed(*snapshot_), processed_at_start_);
    for (auto it = pending_.begin(); it != pending_.end();) {
        if (it->second.ticket - sent_at_start_ <= done) {
            it = pending_.erase(it);
            changed_ = true;
        } else {
            ++it;
        }
    }
}

QString AlarmFeed::pending(std::uint32_t rule) const {
    const auto it = pending_.find(rule);
    return it == pending_.end() ? QString() : it->second.text;
}

QString AlarmFeed::send(std::uint32_t rule, Action action, const QString& reason,
                        std::int64_t duration_ns, const char* pending_text) {
    alarms::OperatorCommand c;
    c.action = action;
    c.alarm = rules()[rule].name;
    c.duration_ns = duration_ns;
    c.user = operator_.toStdString();
    c.reason = reason.trimmed().toStdString();
    session_->request(std::move(c));
    pending_[rule] = {++sent_, QString::fromLatin1(pending_text)};
    Q_EMIT command_sent();
    return {};
}

QString AlarmFeed::acknowledge(std::uint32_t rule) {
    const QString name = QString::fromStdString(rules().at(rule).name);
    if (pending(rule) == QLatin1String("ack requested")) return {};  // a double click sends one
    if (!needs_acknowledgement(snapshot_->alarms.at(rule).state))
        return name + QStringLiteral(": nothing to acknowledge");
    return send(rule, Action::Acknowledge, {}, 0, "ack requested");
}

QString AlarmFeed::shelve(std::uint32_t rule, std::optional<std::int64_t> duration_ns,
                          const QString& reason) {
    const QString name = QString::fromStdString(rules().at(rule).name);
    // ISA-18.2 records why an alarm was shelved; the engine refuses without a reason too.
    if (reason.trimmed().isEmpty()) return name + QStringLiteral(": give a reason to shelve it");
    if (duration_ns && *duration_ns <= 0)
        return name + QStringLiteral(": the shelving time must be above zero");
    return duration_ns ? send(rule, Action::ShelveTimed, reason, *duration_ns, "shelve requested")
                       : send(rule, Action::ShelveOneShot, reason, 0, "shelve requested");
}

QString AlarmFeed::unshelve(std::uint32_t rule) {
    if (snapshot_->alarms.at(rule).shelve == alarms::ShelveKind::None)
        return QString::fromStdString(rules()[rule].name) + QStringLiteral(": is not shelved");
    return send(rule, Action::Unshelve, {}, 0, "unshelve requested");
}

QString AlarmFeed::remove_from_service(std::uint32_t rule, const QString& reason) {
    const QString name = QString::fromStdString(rules().at(rule).name);
    if (reason.trimmed().isEmpty())
        return name + QStringLiteral(": give a reason to remove it from service");
    if (snapshot_->alarms[rule].out_of_service)
        return name + QStringLiteral(": is out of service already");
    return send(rule, Action::RemoveFromService, reason, 0, "removal requested");
}

QString AlarmFeed::return_to_service(std::uint32_t rule) {
    if (!snapshot_->alarms.at(rule).out_of_service)
        return QString::fromStdString(rules()[rule].name) + QStringLiteral(": is in service");
    return send(rule, Action::ReturnToService, {}, 0, "return requested");
}

}  // namespace fovea::runtime::app::gui
