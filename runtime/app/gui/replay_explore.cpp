// The replay window's Explore dock and its links (issue #22 item 4): the dock's items
// are the replay's logs resampled as `fovea explore` resamples them, the timeline shows
// the current brush's focused intervals and jumps between their starts, and while the
// replay cursor is inside one the board's instruments for the brushed signals take the
// brush's DOI there as a pin of that weight (runtime/doi: FocusInput::pin_weights).
// A seek sets them as at its target before the replay rushes there (the board posts
// them to the DOI stage at once, and the links follow the target until the replay
// reaches it): a paused replay's stage takes no step after the rush, so what it shows
// is the DOI the rush gave, which is then the brush's at the target.
// Part of ReplayController (replay_window.h); GUI thread.

#include <QAction>
#include <QDockWidget>
#include <QKeySequence>
#include <QToolBar>

#include "instruments/explore/intervals.h"
#include "runtime/app/board/board_view.h"
#include "runtime/app/explore_items.h"
#include "runtime/app/gui/explore_dock.h"
#include "runtime/app/gui/main_window.h"
#include "runtime/app/gui/replay_timeline.h"
#include "runtime/app/gui/replay_window.h"
#include "runtime/session.h"

namespace fovea::runtime::app::gui {

namespace explore = instruments::explore;

void ReplayController::link_explore_dock() {
    // A fresh session of the project per build, so the dock's items never wait for (nor
    // disturb) the replay shown.
    ItemBuilder builder =
        [project = project_, logs = logs_](
            const std::vector<std::string>& signals, std::int64_t period_ns,
            std::stop_token cancel) -> models::Expected<explore::ItemTable, std::string> {
        auto session = runtime::Session::create(project, {.sources_from_logs = true});
        if (!session) return models::unexpected(session.error().str());
        auto items = replay_items(std::move(*session), logs, signals, period_ns, false, cancel);
        if (!items) return models::unexpected(std::move(items.error()));
        return std::move(items->table);
    };
    explore_ = gui::add_explore_dock(*window_, std::move(builder));
    auto* dock = qobject_cast<QDockWidget*>(explore_->parentWidget());
    connect(explore_, &ExploreDock::focus_changed, this, [this] {
        if (!explore_) return;  // the window is closing
        std::vector<TimelineTrack::Span> spans;
        for (const auto& i : explore_->intervals()) spans.push_back({i.from_ns, i.to_ns});
        timeline_->set_intervals(std::move(spans));
        follow_explore(explore_time());
    });
    connect(dock, &QDockWidget::visibilityChanged, this,
            [this](bool) { follow_explore(explore_time()); });
    // The alarm jumps' keys with Shift (Ctrl+Left/Right stay the alarms').
    auto key = [this](const QKeySequence& keys, auto slot) {
        auto* action = new QAction(bar_);
        action->setShortcut(keys);
        action->setShortcutContext(Qt::WindowShortcut);
        connect(action, &QAction::triggered, this, slot);
        bar_->addAction(action);
    };
    key(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Right), [this] { next_interval(); });
    key(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Left), [this] { previous_interval(); });
}

void ReplayController::follow_explore(std::int64_t data_ns) {
    if (!explore_) return;  // the window is closing
    // The links hold while the dock is shown: a hidden dock leaves the board to the
    // operator's own pins.
    const bool linked = explore_->isVisible();
    const float weight = linked ? explore_->doi_at(data_ns) : 0.0f;
    std::vector<models::SignalId> ids;
    if (weight > 0.0f)
        for (const std::string& name : explore_->brushed_signals())
            if (const auto id = replay_.session->registry().find(name)) ids.push_back(*id);
    for (board::BoardView* board : window_->boards()) board->set_brushed_signals(ids, weight);
    if (linked) explore_->set_cursor_time(data_ns);
}

std::int64_t ReplayController::explore_time() {
    const std::int64_t now = position();
    // A target past the log's end (a seek before the scan found the end) is never reached.
    if (seek_target_ && (now >= *seek_target_ || replay_.session->finished())) seek_target_.reset();
    return seek_target_.value_or(now);
}

// A grid period of grace either way: the replay stops at the data time reached, which may
// lie a sample short of (or, playing, past) the start jumped to.
void ReplayController::next_interval() {
    const auto items = explore_->items();
    if (!items) return;
    if (const auto start =
            explore::next_interval_start(explore_->intervals(), position(), items->period_ns()))
        seek(*start);
}

void ReplayController::previous_interval() {
    const auto items = explore_->items();
    if (!items) return;
    if (const auto start =
            explore::previous_interval_start(explore_->intervals(), position(), items->period_ns()))
        seek(*start);
}

}  // namespace fovea::runtime::app::gui
