#include "runtime/app/gui/view_tabs.h"

#include <QIcon>
#include <QTabBar>
#include <algorithm>

#include "runtime/app/board/board_view.h"
#include "runtime/app/gui/alarm_style.h"

namespace fovea::runtime::app::gui {

ViewTabs::ViewTabs(std::vector<board::BoardView*> boards, const std::vector<QString>& names,
                   QWidget* parent)
    : QTabWidget(parent), boards_(std::move(boards)) {
    setObjectName("view_tabs");
    setDocumentMode(true);
    // Ctrl+Tab belongs to the window's alarm jump, not to cycling the tabs.
    tabBar()->setFocusPolicy(Qt::NoFocus);
    for (std::size_t v = 0; v < boards_.size(); ++v) addTab(boards_[v], names.at(v));
    signals_.resize(boards_.size());
    held_.assign(boards_.size(), {});
    marked_.assign(boards_.size(), models::AlarmPriority::None);
}

board::BoardView& ViewTabs::current_board() const {
    return *boards_.at(static_cast<std::size_t>(std::max(0, currentIndex())));
}

void ViewTabs::refresh(const alarms::AlarmSnapshot* alarms, std::span<const alarms::Rule> rules) {
    // Read from the boards each time: edit mode adds, removes and merges their groups.
    for (std::size_t v = 0; v < boards_.size(); ++v) {
        signals_[v].clear();
        for (const auto& group : boards_[v]->content().groups)
            signals_[v].insert(signals_[v].end(), group.signals.begin(), group.signals.end());
    }
    held_ = view_alarms(signals_, alarms, rules);
    for (std::size_t v = 0; v < held_.size(); ++v) {
        const models::AlarmPriority priority = held_[v].priority;
        if (priority == marked_[v]) continue;  // icons change only when the priority does
        marked_[v] = priority;
        const int tab = static_cast<int>(v);
        setTabIcon(tab, priority == models::AlarmPriority::None
                            ? QIcon()
                            : QIcon(priority_pixmap(priority, true)));
        setTabToolTip(tab,
                      priority == models::AlarmPriority::None
                          ? QString()
                          : tr("unacknowledged alarm, priority %1").arg(priority_text(priority)));
    }
}

int ViewTabs::show_most_important_alarm() {
    const auto view = most_important_view(held_);
    setCurrentIndex(view ? static_cast<int>(*view) : (currentIndex() + 1) % count());
    return currentIndex();
}

}  // namespace fovea::runtime::app::gui
