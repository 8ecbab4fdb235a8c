#pragma once
// A signal's "Add alarm..." (edit mode, issue #20 item 5): a small dialog for a limit
// (hihi, hi, lo, lolo), rate or stale alarm on one signal - kind, limit, deadband, on and
// off delays, priority and message - whose OK hands the [[alarm]] to `add`
// (ProjectEditor::add_alarm, checked as the loader checks a file). A refused alarm shows
// the loader's message in the dialog, which stays open; an accepted one closes it.
// The running session's alarm rules are fixed when it starts (SessionView::alarm_rules()
// is read lock-free by the GUI), so an added alarm is saved with the project (Ctrl+S) and
// evaluated from the next time the project is opened; the dialog says so.
// Thread contract: GUI thread only.

#include <QDialog>
#include <QString>
#include <functional>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/alarms/alarm_config.h"

class QComboBox;
class QLabel;
class QLineEdit;

namespace fovea::runtime::app::gui {

class AlarmDialog final : public QDialog {
    Q_OBJECT
  public:
    using Add = std::function<models::Expected<void, models::Diagnostics>(alarms::AlarmConfig)>;
    AlarmDialog(const QString& signal, Add add, QWidget* parent = nullptr);

    // The loader's message for the last refused alarm (empty before and after a good one).
    QString message() const;
    // OK: the alarm the fields describe, to `add`.
    void accept() override;

  private:
    // The fields as an [[alarm]]; a field that is not a number or duration: its message.
    models::Expected<alarms::AlarmConfig, QString> read_fields() const;
    void kind_changed();

    QString signal_;
    Add add_;
    QLineEdit* name_ = nullptr;
    QComboBox* kind_ = nullptr;
    QLineEdit* limit_ = nullptr;
    QLineEdit* deadband_ = nullptr;
    QLineEdit* on_delay_ = nullptr;
    QLineEdit* off_delay_ = nullptr;
    QComboBox* priority_ = nullptr;
    QLineEdit* text_ = nullptr;
    QLabel* message_ = nullptr;
};

}  // namespace fovea::runtime::app::gui
