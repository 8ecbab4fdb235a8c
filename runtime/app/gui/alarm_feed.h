#pragma once
// What the alarm banner and the alarm list share: the session's newest alarm snapshot
// taken once per display tick (so both widgets show the same moment), the static rule
// facts, and the one way to ask the alarm engine for something: SessionView::request().
//
// Commands are checked here where the GUI can tell (shelving and removal from service
// need a reason, an acknowledgement needs something to acknowledge) and then queued to
// the engine thread, which applies them at its next tick. Until the engine has taken a
// command, the alarm shows it as pending ("ack requested"), because the state the
// operator sees comes only from snapshots. The engine's rejections arrive in the
// snapshot (last_rejection) and the list shows them.
//
// Thread contract: GUI thread only. Reads the session only through its SessionView
// (snapshots, rules, commands); never locks or waits for the engine thread.

#include <QObject>
#include <QString>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "models/signal_registry.h"
#include "runtime/alarms/rule.h"
#include "runtime/alarms/snapshot.h"
#include "runtime/session_view.h"

namespace fovea::runtime::app::gui {

class AlarmFeed final : public QObject {
    Q_OBJECT
  public:
    explicit AlarmFeed(runtime::SessionView& session, QObject* parent = nullptr);

    // Reads `session` from now on (a replay's seek back: the same project, so the same
    // rules). Commands still pending are forgotten: the old session took them or not.
    void set_session(runtime::SessionView& session);

    // The display tick: takes the newest snapshot. `data_time_ns` is the engine's data
    // time now (a snapshot is only published when something changed, so ages run on it).
    void update(std::int64_t data_time_ns);

    const alarms::AlarmSnapshot& snapshot() const { return *snapshot_; }
    const std::vector<alarms::Rule>& rules() const { return session_->alarm_rules(); }
    const models::SignalRegistry& registry() const { return session_->registry(); }
    const alarms::AlarmSettings& settings() const { return session_->project().alarm_settings; }
    std::int64_t now_ns() const { return now_ns_; }
    // True when the last update() brought a snapshot the widgets have not seen.
    bool changed() const { return changed_; }

    // Who the commands are from (shown in the notes): $USER, else "operator".
    const QString& operator_name() const { return operator_; }
    void set_operator_name(QString name) { operator_ = std::move(name); }

    // Each returns an empty string when the command was sent, else why not (for the
    // operator, naming the alarm). Nothing is sent when the check fails.
    QString acknowledge(std::uint32_t rule);
    // duration: nullopt shelves one-shot (until the condition next returns to normal).
    QString shelve(std::uint32_t rule, std::optional<std::int64_t> duration_ns,
                   const QString& reason);
    QString unshelve(std::uint32_t rule);
    QString remove_from_service(std::uint32_t rule, const QString& reason);
    QString return_to_service(std::uint32_t rule);

    // A command for this alarm the engine has not taken yet ("ack requested"), or empty.
    QString pending(std::uint32_t rule) const;
    std::uint64_t commands_sent() const { return sent_; }

  Q_SIGNALS:
    void command_sent();

  private:
    QString send(std::uint32_t rule, alarms::OperatorCommand::Action action, const QString& reason,
                 std::int64_t duration_ns, const char* pending_text);

    void take_first_snapshot();

    runtime::SessionView* session_;
    std::shared_ptr<const alarms::AlarmSnapshot> snapshot_;
    std::int64_t now_ns_ = 0;
    bool changed_ = true;
    bool new_session_ = false;
    QString operator_;
    // Commands are counted; the engine counts those it applied or rejected, so a
    // command is pending while the engine's count is below its ticket.
    std::uint64_t sent_ = 0;
    std::uint64_t sent_at_start_ = 0;  // sent_ when this session was taken
    std::uint64_t processed_at_start_ = 0;
    struct Pending {
        std::uint64_t ticket;
        QString text;
    };
    std::map<std::uint32_t, Pending> pending_;
};

}  // namespace fovea::runtime::app::gui
