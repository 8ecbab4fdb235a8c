#pragma once
// The control-room window: the board in the middle, docks for alarms, signals and
// the volume and SDOF panels, a status bar per bus and device, and a replay
// timeline when the source is a log. F11 toggles the full-screen control-room mode,
// in which nothing ever pops up over the board (dialogs become inline dock pages).
// Thread contract: GUI thread only. The session runs on its own threads; the window
// sees it only through a SessionView (snapshots and lock-free reads at the display
// tick, operator actions as queued commands), so a replay can swap the session behind
// the same window.

#include <QMainWindow>
#include <QString>
#include <filesystem>
#include <functional>
#include <span>
#include <variant>
#include <vector>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/project_comments.h"
#include "runtime/session_view.h"

class QAction;
class QDockWidget;
class QLabel;
class QMenu;
class QSettings;
class QTimer;

namespace fovea::runtime::app::gui {

class SignalBrowser;
class ProjectEditor;
class GroupInspector;
class AlarmDialog;
class AlarmFeed;
class AlarmBanner;
class AlarmList;
class ViewTabs;
}  // namespace fovea::runtime::app::gui

namespace fovea::runtime::app::board {
class BoardView;
}

namespace fovea::runtime::app::gui {

class MainWindow final : public QMainWindow {
    Q_OBJECT
  public:
    // `board` is the central widget (owned by the window from here on), made for the
    // same session.
    MainWindow(runtime::SessionView& session, board::BoardView* board, QWidget* parent = nullptr);
    // One board per view of the project (runtime/view_boards.h), in its order: with more
    // than one they are tabs (view_tabs.h). The window owns them.
    MainWindow(runtime::SessionView& session, std::vector<board::BoardView*> boards,
               QWidget* parent = nullptr);
    ~MainWindow() override;

    // Shows `session` from the next tick on: another session of the same project (a
    // replay's seek back). Widgets, docks, camera, pins and modes stay as they are; the
    // previous session may go once this returns.
    void set_session(runtime::SessionView& session);
    runtime::SessionView& session() const { return *session_; }

    bool control_room_mode() const { return control_room_; }
    void set_control_room_mode(bool on);
    SignalBrowser& signal_browser() { return *signals_; }
    // The board shown: the current tab's.
    board::BoardView& board() { return *board_; }
    std::span<board::BoardView* const> boards() const { return boards_; }
    ViewTabs* view_tabs() { return view_tabs_; }  // null for a project of one view
    // The alarm banner above the board and the alarm list dock (alarm_banner.h, alarm_list.h).
    AlarmBanner& alarm_banner() { return *alarm_banner_; }
    AlarmList& alarm_list() { return *alarm_list_; }
    // Adds a dock (the volume and SDOF panels come from their own modules).
    QDockWidget* add_panel(const QString& title, QWidget* panel, Qt::DockWidgetArea area);
    // The same, with its show/hide action in the View menu (and on the window, so its key
    // works in control-room mode too).
    QDockWidget* add_view_panel(const QString& title, QWidget* panel, Qt::DockWidgetArea area);
    // Called at every display tick with the data time shown, after the board (panels
    // that follow the process, e.g. the volume's linked objects; they read session()).
    void on_tick(std::function<void(std::int64_t)> callback) {
        tick_callbacks_.push_back(std::move(callback));
    }
    // Data seconds per wall second of paced sources (a simulator at 10x: 10), for the
    // latency the debug overlay shows. Defaults to the project's simulator speed.
    void set_data_speed(double speed) { session_speed_ = speed > 0 ? speed : 1.0; }
    // File > Save project as...: the session's project written to `file` through the
    // project writer (runtime/project_writer.h), with `comments` set here (a project
    // that `open --dbc` built in memory explains itself as `fovea new` would).
    models::Expected<std::monostate, models::Diagnostic> save_project_as(
        const std::filesystem::path& file) const;
    void set_project_comments(runtime::ProjectComments comments) {
        project_comments_ = std::move(comments);
    }
    // Edit mode (Ctrl+E; locked by [project] editable = false): anchor handles on the
    // board, every edit on the editor's undo stack (Ctrl+Z, Ctrl+Shift+Z), Ctrl+S saves
    // in place. Save as writes the edited project.
    ProjectEditor& editor() { return *editor_; }
    // Edit mode's dock for the group clicked on the board (group_inspector.h).
    GroupInspector& inspector() { return *inspector_; }
    // Edit mode: "Add alarm..." on `signal` (the signal browser's and an instrument's
    // context menu), a dialog of the window's (alarm_dialog.h); null outside edit mode
    // and in the control-room mode (nothing pops up over the board there).
    AlarmDialog* open_alarm_dialog(const QString& signal);
    // Edit mode: the group named `group` deleted (Delete on the selected group, or the
    // instrument's context menu), one edit on the undo stack; a refusal is shown in the
    // status bar and changes nothing.
    void delete_group(const QString& group);
    bool edit_mode() const;
    void set_edit_mode(bool on);

  Q_SIGNALS:
    // After set_session(): panels holding something of the old session take the new one.
    void session_replaced();

  protected:
    void closeEvent(QCloseEvent* event) override;
    void showEvent(QShowEvent* event) override;

  private:
    void build_menus();
    void build_status_bar();
    void build_source_status();  // one label per source of the session
    void tick();
    void update_status();
    double display_latency_ms(std::int64_t shown_data_time) const;
    QString settings_group() const;
    void restore_settings();
    // Geometry, docks and camera for this project (on close; restored when first shown).
    void save_settings();

    void connect_board(board::BoardView* board);
    // The inspector dock, and every board showing the groups it edits.
    void build_inspector();
    // "Add alarm..." in the signal browser's and the instruments' context menus.
    void build_alarm_menus();
    // An edit refused: the loader's (or the editor's) words in the status bar.
    void show_refusal(const models::Diagnostics& refused);
    // Ctrl+Tab and the tabs' alarm marks; only with more than one view.
    void build_view_tabs(QWidget* centre);
    void save_camera(QSettings& settings) const;
    void restore_camera(const QSettings& settings);

    runtime::SessionView* session_;
    runtime::ProjectComments project_comments_;
    std::vector<board::BoardView*> boards_;
    board::BoardView* board_ = nullptr;  // the current one
    ViewTabs* view_tabs_ = nullptr;
    QTimer* display_timer_ = nullptr;
    SignalBrowser* signals_ = nullptr;
    QDockWidget* signals_dock_ = nullptr;
    QDockWidget* shortcuts_dock_ = nullptr;
    QMenu* view_menu_ = nullptr;
    AlarmFeed* alarm_feed_ = nullptr;
    AlarmBanner* alarm_banner_ = nullptr;
    AlarmList* alarm_list_ = nullptr;
    QDockWidget* alarms_dock_ = nullptr;
    QAction* control_room_action_ = nullptr;
    ProjectEditor* editor_ = nullptr;
    GroupInspector* inspector_ = nullptr;
    QDockWidget* inspector_dock_ = nullptr;
    QAction* edit_mode_action_ = nullptr;
    QAction* context_blur_action_ = nullptr;
    QAction* debug_overlay_action_ = nullptr;
    struct SourceStatusView {
        QLabel* label;
        std::uint64_t last_samples = 0;
        qint64 last_ms = 0;
    };
    std::vector<SourceStatusView> source_status_;
    QLabel* engine_status_ = nullptr;
    std::vector<std::function<void(std::int64_t)>> tick_callbacks_;
    bool control_room_ = false;
    bool settings_restored_ = false;
    double session_speed_ = 1.0;  // data seconds per wall second of the paced sources
    QByteArray state_before_control_room_;
};

}  // namespace fovea::runtime::app::gui
