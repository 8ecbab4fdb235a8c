#pragma once
// The alarm list (a dock): every alarm with its priority, state, message, value,
// quality, since, shelved-until and operator note; a search field, one toggle per
// priority and a state group (those needing attention, unacknowledged, acknowledged,
// shelved / suppressed / out of service apart, or all); sorting by any column.
//
// Actions work on the selected rows: acknowledge (button or A), acknowledge every
// listed alarm (Shift+A), shelve with a reason and a duration or one-shot (S), unshelve,
// remove from service with a reason, return to service. Shelving and removal open a
// small form inside the dock, never a dialog: in control-room mode nothing may pop up
// over the board. Commands go to the engine through AlarmFeed; a command the engine has
// not taken yet is shown as pending, and the engine's last rejection is shown below.
// Thread contract: GUI thread only.

#include <QWidget>
#include <cstdint>
#include <vector>

#include "runtime/app/gui/alarm_table.h"

class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QTableView;
class QToolButton;

namespace fovea::runtime::app::gui {

class AlarmFeed;

class AlarmList final : public QWidget {
    Q_OBJECT
  public:
    explicit AlarmList(AlarmFeed& feed, QWidget* parent = nullptr);

    // The display tick, after AlarmFeed::update().
    void refresh();

    // What the operator acts on: the selected rows' rules, in the order shown.
    std::vector<std::uint32_t> selected_rules() const;
    std::vector<std::uint32_t> listed_rules() const;
    void select_rule(std::uint32_t rule);  // selects its row, if it is listed

    void acknowledge_selected();
    void acknowledge_listed();
    void begin_shelve();  // opens the inline form for the selection
    void begin_remove_from_service();
    void unshelve_selected();
    void return_selected_to_service();
    void confirm_form();
    void cancel_form();

    // The parts, for the window (focus) and for tests.
    QTableView* view() const { return view_; }
    AlarmTableModel& table() { return table_; }
    AlarmFilter& filter() { return filter_; }
    QLineEdit* search_field() const { return search_; }
    QToolButton* priority_button(int rank) const {
        return priority_buttons_.at(static_cast<std::size_t>(rank));
    }
    QComboBox* state_box() const { return state_box_; }
    QPushButton* ack_button() const { return ack_; }
    QPushButton* ack_listed_button() const { return ack_listed_; }
    QPushButton* shelve_button() const { return shelve_; }
    QPushButton* unshelve_button() const { return unshelve_; }
    QPushButton* remove_button() const { return remove_; }
    QPushButton* return_button() const { return return_; }
    QWidget* form() const { return form_; }
    QLineEdit* reason_field() const { return reason_; }
    QComboBox* duration_box() const { return duration_; }
    QPushButton* confirm_button() const { return confirm_; }
    QLabel* message_label() const { return message_; }
    QLabel* rejection_label() const { return rejection_; }
    QLabel* status_label() const { return status_; }
    QSize sizeHint() const override { return {900, 240}; }  // a bottom dock: wide, a few rows

  private:
    enum class FormMode { Shelve, RemoveFromService };
    QWidget* build_filters();
    QWidget* build_actions();
    QWidget* build_form();
    void open_form(FormMode mode);
    void report(const QStringList& problems);
    void update_actions();
    void update_status();

    AlarmFeed& feed_;
    AlarmTableModel table_;
    AlarmFilter filter_;
    QTableView* view_ = nullptr;
    QLineEdit* search_ = nullptr;
    std::vector<QToolButton*> priority_buttons_;
    QComboBox* state_box_ = nullptr;
    QPushButton *ack_ = nullptr, *ack_listed_ = nullptr, *shelve_ = nullptr, *unshelve_ = nullptr,
                *remove_ = nullptr, *return_ = nullptr;
    QWidget* form_ = nullptr;
    QLabel* form_title_ = nullptr;
    QLineEdit* reason_ = nullptr;
    QLabel* duration_label_ = nullptr;
    QComboBox* duration_ = nullptr;
    QPushButton *confirm_ = nullptr, *cancel_ = nullptr;
    FormMode form_mode_ = FormMode::Shelve;
    std::vector<std::uint32_t> form_rules_;  // the selection when the form was opened
    QLabel* message_ = nullptr;              // what the GUI refused, and why
    QLabel* rejection_ = nullptr;  // what the engine refused (AlarmSnapshot::last_rejection)
    QLabel* status_ = nullptr;
};

}  // namespace fovea::runtime::app::gui
