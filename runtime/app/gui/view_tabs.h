#pragma once
// The views of a project as tabs, one board each ([[view]], runtime/view_boards.h), over
// one session: the same DOI stage and alarms underneath every tab. A tab whose view holds
// an unacknowledged alarm shows that alarm's priority symbol (the board's symbols and
// ISA-101 colours, alarm_style.h); show_most_important_alarm() (Ctrl+Tab) brings up the
// view of the most important one (view_alarms.h).
// Thread contract: GUI thread only.

#include <QTabWidget>
#include <optional>
#include <span>
#include <vector>

#include "models/alarm_priority.h"
#include "runtime/alarms/rule.h"
#include "runtime/alarms/snapshot.h"
#include "runtime/app/gui/view_alarms.h"

namespace fovea::runtime::app::board {
class BoardView;
}

namespace fovea::runtime::app::gui {

class ViewTabs final : public QTabWidget {
    Q_OBJECT
  public:
    // The tabs take the boards (one per view, in the project's order) and their names.
    ViewTabs(std::vector<board::BoardView*> boards, const std::vector<QString>& names,
             QWidget* parent = nullptr);

    std::span<board::BoardView* const> boards() const { return boards_; }
    board::BoardView& current_board() const;

    // Marks the tabs from the alarm snapshot (at every display tick; `alarms` may be null).
    void refresh(const alarms::AlarmSnapshot* alarms, std::span<const alarms::Rule> rules);
    // The alarm tab `index` is marked with (priority None: none).
    const ViewAlarm& tab_alarm(int index) const {
        return held_.at(static_cast<std::size_t>(index));
    }
    // Ctrl+Tab: the view of the most important unacknowledged alarm, or with none the
    // next tab. Returns the tab now shown.
    int show_most_important_alarm();

  private:
    std::vector<board::BoardView*> boards_;
    std::vector<std::vector<models::SignalId>> signals_;  // per view, as of the last refresh
    std::vector<ViewAlarm> held_;
    std::vector<models::AlarmPriority> marked_;  // the symbol each tab shows now
};

}  // namespace fovea::runtime::app::gui
