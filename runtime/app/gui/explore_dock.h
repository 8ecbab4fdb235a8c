#pragma once
// The explore panel as a dock of the main window (issue #22 items 1 and 4): the panel of
// instruments/explore/panel on items an ItemBuilder makes (the replay's logs resampled
// as `fovea explore` does, or the live history), a list of the project's signals whose
// checked ones are the axes, the rate of the grid, the brush list, and the current
// brush's focused intervals and its DOI at a data time for the timeline and the board.
// Items are built when the dock is first shown, on a worker thread of the dock's own;
// the GUI thread never waits for one, except when the dock closes (it joins the build
// in flight).
// Thread contract: GUI thread; the builder runs on the worker thread.

#include <QWidget>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "instruments/explore/intervals.h"
#include "instruments/explore/item_table.h"
#include "models/expected.h"
#include "models/signal_registry.h"
#include "runtime/project.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPushButton;

namespace fovea::instruments::explore {
class ExploreView;
}

namespace fovea::runtime::app::gui {

class MainWindow;

// Items of `signals` on a grid of `period_ns`. Called on the dock's worker thread; it
// must not touch widgets. `cancel` is asked to stop when the dock goes (the window
// closes): a long build should then return soon, with any error.
using ItemBuilder = std::function<models::Expected<instruments::explore::ItemTable, std::string>(
    const std::vector<std::string>& signals, std::int64_t period_ns, std::stop_token cancel)>;

class ExploreDock final : public QWidget {
    Q_OBJECT
  public:
    // The axes start as the signals the project's [[brush]] tables name, or else the
    // first group's; the brushes are the project's, the first one current.
    // The list offers every signal of `registry`.
    ExploreDock(const runtime::Project& project, const models::SignalRegistry& registry,
                ItemBuilder builder, QWidget* parent = nullptr);
    ~ExploreDock() override;

    instruments::explore::ExploreView& view() { return *view_; }
    QListWidget& signal_list() { return *signals_; }
    QPushButton& refresh_button() { return *refresh_; }
    // The checked signals, in the list's order.
    std::vector<std::string> chosen_signals() const;
    void set_chosen_signals(const std::vector<std::string>& names);
    // Grid rate in Hz (default 10, as `fovea explore --rate`).
    void set_rate_hz(double hz);
    // Builds the items again from the builder (the live history: its newest minutes).
    void rebuild();
    bool building() const { return worker_.joinable() && !build_done_; }
    std::shared_ptr<const instruments::explore::ItemTable> items() const { return items_; }

    // The current brush's focused intervals (none without a brush or items).
    const std::vector<instruments::explore::FocusedInterval>& intervals() const {
        return intervals_;
    }
    // The signals the current brush names (none without a brush).
    std::vector<std::string> brushed_signals() const;
    // The current brush's DOI at data time t: that of the item there while t is inside a
    // focused interval, else 0.
    float doi_at(std::int64_t t_ns) const;
    // The replay cursor: the panel highlights the item there.
    void set_cursor_time(std::int64_t t_ns);
    QString status_text() const;

  Q_SIGNALS:
    // New items were shown (after a build) or the current brush changed: intervals and
    // brushed signals may differ.
    void focus_changed();
    void items_built();

  protected:
    void showEvent(QShowEvent* event) override;

  private:
    void fill_signal_list(const runtime::Project& project, const models::SignalRegistry& registry);
    void fill_brushes(const runtime::Project& project);
    void refresh_brush_choice();
    void finish_build(std::uint64_t generation,
                      models::Expected<instruments::explore::ItemTable, std::string> built);
    void update_focus();

    ItemBuilder builder_;
    instruments::explore::ExploreView* view_ = nullptr;
    QListWidget* signals_ = nullptr;
    QComboBox* brush_choice_ = nullptr;
    QDoubleSpinBox* rate_ = nullptr;
    QPushButton* refresh_ = nullptr;
    QLabel* status_ = nullptr;
    bool updating_ = false;
    bool asked_ = false;  // the first build waits until the dock is first shown

    std::shared_ptr<const instruments::explore::ItemTable> items_;
    std::vector<instruments::explore::FocusedInterval> intervals_;
    QString build_message_;
    std::optional<std::int64_t> cursor_ns_;
    std::uint64_t generation_ = 0;  // of the newest build asked for
    bool rebuild_pending_ = false;  // asked while one ran
    std::atomic<bool> build_done_{true};
    std::jthread worker_;
};

// The dock in `window` (View > Explore, hidden until asked for; the window's settings
// remember it) on the items `builder` makes, of the window's session's project.
ExploreDock* add_explore_dock(MainWindow& window, ItemBuilder builder);
// `fovea open`: the dock on the live history (history_items.h); Refresh (or the first
// showing) takes the history as it is then.
ExploreDock* add_history_explore_dock(MainWindow& window);

}  // namespace fovea::runtime::app::gui
