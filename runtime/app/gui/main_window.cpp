#include "runtime/app/gui/main_window.h"

#include <QAction>
#include <QCloseEvent>
#include <QDateTime>
#include <QDockWidget>
#include <QFileDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSignalBlocker>
#include <QStatusBar>
#include <QTableView>
#include <QTextBrowser>
#include <QTimer>
#include <QVBoxLayout>

#include "runtime/app/board/board_view.h"
#include "runtime/app/board/follow_groups.h"
#include "runtime/app/gui/alarm_banner.h"
#include "runtime/app/gui/alarm_dialog.h"
#include "runtime/app/gui/alarm_feed.h"
#include "runtime/app/gui/alarm_list.h"
#include "runtime/app/gui/group_inspector.h"
#include "runtime/app/gui/project_editor.h"
#include "runtime/app/gui/signal_table.h"
#include "runtime/app/gui/view_tabs.h"
#include "runtime/project_writer.h"

namespace fovea::runtime::app::gui {

namespace {

constexpr int kDisplayIntervalMs = 16;  // about 60 Hz
constexpr int kEditMessageMs = 8000;    // a refused edit's message in the status bar

struct Shortcut {
    const char* keys;
    const char* what;
};
constexpr Shortcut kShortcuts[] = {
    {"F11", "full-screen control-room mode (no pop-ups over the board)"},
    {"drag, arrow keys", "rotate the model"},
    {"wheel, + / -", "zoom"},
    {"P", "perspective / orthographic view"},
    {"Home", "reset the view"},
    {"click an instrument", "pin it (or unpin): pinned signals stay in focus"},
    {"Ctrl+F", "search signals"},
    {"Ctrl+Return", "acknowledge the alarm in the banner (or click Ack)"},
    {"Ctrl+L", "show the alarm list and put the keyboard there"},
    {"Ctrl+Tab", "views: go to the view of the most important unacknowledged alarm"},
    {"Ctrl+Left / Ctrl+Right (replay)", "seek to the previous / next alarm"},
    {"Ctrl+Shift+Left / Right (replay)", "seek to the previous / next Explore brush interval"},
    {"A (alarm list)", "acknowledge the selected alarms"},
    {"Shift+A (alarm list)", "acknowledge every alarm listed"},
    {"S (alarm list)", "shelve the selected alarms: reason and duration in the dock"},
    {"Ctrl+E", "edit mode: drag an anchor's ring to move it (unless the project is locked)"},
    {"click an instrument (edit mode)", "inspect its group: caption, labels, ranges, levels"},
    {"right-click a signal (edit mode)", "add a limit, rate or stale alarm (saved by Ctrl+S)"},
    {"drag signals onto the board (edit mode)", "a new group of them, anchored there"},
    {"drag an instrument onto another (edit mode)", "merge the two groups"},
    {"Delete (edit mode)", "delete the selected group"},
    {"Ctrl+Z / Ctrl+Shift+Z", "undo / redo an edit"},
    {"Ctrl+S", "save the edits into the project file, comments kept (previous: .bak)"},
    {"Ctrl+Q", "quit"},
    {"F1", "show or hide this list"},
    {"F9", "blur the context instruments (semantic depth of field)"},
    {"F12", "debug overlay: frame time and latency"},
};

QString shortcuts_html() {
    QString html = QStringLiteral("<table cellspacing=6>");
    for (const auto& s : kShortcuts)
        html += QStringLiteral("<tr><td><b>%1</b></td><td>%2</td></tr>").arg(s.keys, s.what);
    return html + QStringLiteral("</table>");
}

}  // namespace

MainWindow::MainWindow(runtime::SessionView& session, board::BoardView* board, QWidget* parent)
    : MainWindow(session, std::vector<board::BoardView*>{board}, parent) {}

MainWindow::MainWindow(runtime::SessionView& session, std::vector<board::BoardView*> boards,
                       QWidget* parent)
    : QMainWindow(parent), session_(&session), boards_(std::move(boards)), board_(boards_.at(0)) {
    setObjectName("FoveaMainWindow");
    const auto& project = session_->project();
    setWindowTitle(
        QStringLiteral("Fovea - %1")
            .arg(QString::fromStdString(project.name.empty() ? project.file.filename().string()
                                                             : project.name)));
    setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowTabbedDocks);

    // The alarm banner above the board; both alarm widgets read one snapshot per tick.
    alarm_feed_ = new AlarmFeed(*session_, this);
    alarm_banner_ = new AlarmBanner(*alarm_feed_, this);
    auto* centre = new QWidget(this);
    auto* column = new QVBoxLayout(centre);
    column->setContentsMargins(0, 0, 0, 0);
    column->setSpacing(0);
    column->addWidget(alarm_banner_);
    if (boards_.size() > 1)
        build_view_tabs(centre);
    else
        column->addWidget(board_, 1);
    setCentralWidget(centre);
    for (const auto& bus : project.buses)
        if (bus.kind == adapters::can::BusConfig::Kind::Sim && bus.speed > 0)
            set_data_speed(bus.speed);
    signals_ = new SignalBrowser(session_->model(), this);
    signals_dock_ = add_panel(tr("Signals"), signals_, Qt::RightDockWidgetArea);
    alarm_list_ = new AlarmList(*alarm_feed_, this);
    alarms_dock_ = add_panel(tr("Alarms"), alarm_list_, Qt::BottomDockWidgetArea);
    editor_ = new ProjectEditor(project, this);
    build_inspector();
    for (auto* board : boards_) connect_board(board);
    build_alarm_menus();
    connect(&signals_->table(), &SignalTableModel::pins_changed, this, [this] {
        for (auto* board : boards_) board->set_pinned_signals(signals_->table().pins());
    });
    // An anchor is the project's: every view showing a group anchored to it follows.
    editor_->on_anchor_moved([this](const std::string& name, QVector3D at) {
        for (auto* board : boards_) board->move_anchor(name, {at.x(), at.y(), at.z()});
    });

    auto* shortcuts = new QTextBrowser(this);
    shortcuts->setHtml(shortcuts_html());
    shortcuts_dock_ = add_panel(tr("Keyboard shortcuts"), shortcuts, Qt::RightDockWidgetArea);
    shortcuts_dock_->hide();

    build_menus();
    build_status_bar();
    resize(1600, 900);  // settings are restored when first shown, once every dock exists

    display_timer_ = new QTimer(this);
    display_timer_->setTimerType(Qt::PreciseTimer);
    connect(display_timer_, &QTimer::timeout, this, &MainWindow::tick);
    display_timer_->start(kDisplayIntervalMs);
}

MainWindow::~MainWindow() = default;

void MainWindow::connect_board(board::BoardView* board) {
    // Pins go both ways: clicking an instrument pins its signals in the browser, and the
    // browser's pins raise the interest of every group that shows them.
    connect(board, &board::BoardView::pin_requested, this,
            [this, board](std::size_t group, bool pin) {
                for (auto id : board->content().groups[group].signals)
                    signals_->table().set_pinned(id, pin);
            });
    connect(board, &board::BoardView::anchor_dragged, editor_, &ProjectEditor::move_anchor);
    connect(board, &board::BoardView::group_menu_requested, this,
            [this](const QString& group, const QPoint& global) {
                const auto index = editor_->group_index(group.toStdString());
                if (control_room_ || !index) return;
                QMenu menu;
                for (const auto& signal : editor_->project().groups[*index].signals) {
                    const QString name = QString::fromStdString(signal);
                    menu.addAction(tr("Add alarm on %1...").arg(name), this,
                                   [this, name] { open_alarm_dialog(name); });
                }
                menu.addSeparator();
                menu.addAction(tr("Delete group %1").arg(group), this,
                               [this, group] { delete_group(group); });
                menu.exec(global);
            });
    connect(board, &board::BoardView::group_selected, this, [this](const QString& group) {
        inspector_->show_group(group.toStdString());
        inspector_dock_->show();
    });
    connect(board, &board::BoardView::delete_requested, this, &MainWindow::delete_group);
    connect(board, &board::BoardView::signals_dropped, this,
            [this, board](const QStringList& dropped, const QVector3D& at) {
                if (!edit_mode() || control_room_) return;
                std::vector<std::string> names;
                for (const auto& name : dropped) names.push_back(name.toStdString());
                auto added =
                    editor_->add_group(names, at, board->content().view, session_->registry());
                if (!added) show_refusal(added.error());
            });
    connect(board, &board::BoardView::drop_refused, this,
            [this](const QString& message) { statusBar()->showMessage(message, kEditMessageMs); });
    connect(board, &board::BoardView::merge_requested, this,
            [this](const QString& dragged, const QString& target) {
                if (!edit_mode() || control_room_) return;
                auto merged = editor_->merge_groups(dragged.toStdString(), target.toStdString(),
                                                    session_->registry());
                if (!merged) show_refusal(merged.error());
            });
}

void MainWindow::build_inspector() {
    inspector_ = new GroupInspector(*editor_, this);
    inspector_dock_ = add_panel(tr("Inspector"), inspector_, Qt::LeftDockWidgetArea);
    inspector_dock_->hide();
    // A group's keys belong to the project: every view showing the group redraws it.
    editor_->on_groups_changed([this](const std::vector<std::string>& touched) {
        session_->set_groups(editor_->project().groups);
        for (auto* board : boards_)
            board::follow_groups(*board, editor_->project(), session_->registry(), touched);
    });
    editor_->on_group_changed([this](std::size_t group) {
        session_->set_groups(editor_->project().groups);  // its signals or valid range
        for (auto* board : boards_) {
            models::Diagnostics unknown;  // its signals were checked when the session began
            board->replace_group(
                board::group_content(editor_->project(), group, session_->registry(), unknown));
        }
    });
}

void MainWindow::build_alarm_menus() {
    QTableView* view = signals_->view();
    view->setContextMenuPolicy(Qt::CustomContextMenu);
    connect(view, &QWidget::customContextMenuRequested, this, [this, view](const QPoint& at) {
        const QModelIndex index = view->indexAt(at);
        if (!index.isValid() || !edit_mode() || control_room_) return;
        const QString name = index.siblingAtColumn(SignalTableModel::Name).data().toString();
        QMenu menu;
        menu.addAction(tr("Add alarm on %1...").arg(name), this,
                       [this, name] { open_alarm_dialog(name); });
        menu.exec(view->viewport()->mapToGlobal(at));
    });
}

void MainWindow::delete_group(const QString& group) {
    if (!edit_mode() || control_room_) return;
    if (auto deleted = editor_->remove_group(group.toStdString()); !deleted)
        show_refusal(deleted.error());
}

void MainWindow::show_refusal(const models::Diagnostics& refused) {
    QStringList lines;
    for (const auto& d : refused.items()) lines << QString::fromStdString(d.message);
    statusBar()->showMessage(lines.join(QStringLiteral("; ")), kEditMessageMs);
}

AlarmDialog* MainWindow::open_alarm_dialog(const QString& signal) {
    // Nothing pops up over the board in the control-room mode.
    if (!edit_mode() || control_room_) return nullptr;
    auto* dialog = new AlarmDialog(
        signal, [this](alarms::AlarmConfig a) { return editor_->add_alarm(std::move(a)); }, this);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->open();
    return dialog;
}

void MainWindow::build_view_tabs(QWidget* centre) {
    std::vector<QString> names;
    for (auto* board : boards_) names.push_back(QString::fromStdString(board->content().view));
    view_tabs_ = new ViewTabs(boards_, names, centre);
    centre->layout()->addWidget(view_tabs_);
    static_cast<QVBoxLayout*>(centre->layout())->setStretchFactor(view_tabs_, 1);
    // Only the board shown ticks and tells the DOI stage where its groups are on screen;
    // the others keep their camera and layout for when they are shown again.
    connect(view_tabs_, &QTabWidget::currentChanged, this, [this](int tab) {
        if (tab >= 0) board_ = boards_[static_cast<std::size_t>(tab)];
    });
    auto* jump = new QAction(tr("Go to the view of the most important alarm"), this);
    jump->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Tab));
    jump->setShortcutContext(Qt::WindowShortcut);
    connect(jump, &QAction::triggered, this, [this] { view_tabs_->show_most_important_alarm(); });
    addAction(jump);
}

void MainWindow::set_session(runtime::SessionView& session) {
    session_ = &session;
    // The new session's DOI stage starts on the project as opened: give it the edits.
    if (editor_->project().groups != session.project().groups)
        session.set_groups(editor_->project().groups);
    // The board shown last, so that its screen state is what the new DOI stage starts from.
    for (auto* board : boards_)
        if (board != board_) board->set_session(session);
    board_->set_session(session);
    alarm_feed_->set_session(session);
    signals_->set_model(session.model());
    build_source_status();
    Q_EMIT session_replaced();
}

models::Expected<std::monostate, models::Diagnostic> MainWindow::save_project_as(
    const std::filesystem::path& file) const {
    return runtime::save_project(editor_->project(), file,
                                 project_comments_.empty() ? nullptr : &project_comments_);
}

bool MainWindow::edit_mode() const {
    return board_->edit_mode();
}

void MainWindow::set_edit_mode(bool on) {
    if (on && !editor_->editable()) return;
    edit_mode_action_->setChecked(on);
}

QDockWidget* MainWindow::add_panel(const QString& title, QWidget* panel, Qt::DockWidgetArea area) {
    auto* dock = new QDockWidget(title, this);
    dock->setObjectName(title);  // stable names let saveState()/restoreState() find docks
    dock->setWidget(panel);
    addDockWidget(area, dock);
    return dock;
}

QDockWidget* MainWindow::add_view_panel(const QString& title, QWidget* panel,
                                        Qt::DockWidgetArea area) {
    QDockWidget* dock = add_panel(title, panel, area);
    view_menu_->addAction(dock->toggleViewAction());
    addAction(dock->toggleViewAction());
    return dock;
}

void MainWindow::build_menus() {
    auto* file = menuBar()->addMenu(tr("&File"));
    auto* save_as = file->addAction(tr("Save project &as..."), this, [this] {
        const QString suggested = QString::fromStdString(session_->project().file.string());
        const QString chosen = QFileDialog::getSaveFileName(this, tr("Save project as"), suggested,
                                                            tr("Fovea projects (*.toml)"));
        if (chosen.isEmpty()) return;
        if (auto saved = save_project_as(chosen.toStdString()); !saved)
            QMessageBox::warning(this, tr("Save project as"),
                                 QString::fromStdString(saved.error().str()));
    });
    save_as->setShortcut(QKeySequence::SaveAs);
    auto* save = file->addAction(tr("&Save project"), this, [this] {
        if (auto saved = editor_->save(); !saved)
            QMessageBox::warning(this, tr("Save project"),
                                 QString::fromStdString(saved.error().str()));
    });
    save->setShortcut(QKeySequence::Save);
    file->insertAction(save_as, save);
    auto* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);

    auto* edit = menuBar()->addMenu(tr("&Edit"));
    edit_mode_action_ = edit->addAction(tr("Edit mode"));
    edit_mode_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
    edit_mode_action_->setCheckable(true);
    edit_mode_action_->setEnabled(editor_->editable());
    if (!editor_->editable())
        edit_mode_action_->setToolTip(tr("locked by [project] editable = false"));
    connect(edit_mode_action_, &QAction::toggled, this, [this](bool on) {
        for (auto* board : boards_) board->set_edit_mode(on);
        inspector_dock_->setVisible(on);
        if (!on) inspector_->show_group(std::nullopt);
    });
    auto* undo = editor_->undo_stack().createUndoAction(this, tr("&Undo"));
    undo->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Z));
    auto* redo = editor_->undo_stack().createRedoAction(this, tr("&Redo"));
    redo->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z));
    edit->addAction(undo);
    edit->addAction(redo);

    auto* view = menuBar()->addMenu(tr("&View"));
    view_menu_ = view;
    control_room_action_ = view->addAction(tr("Control-room mode"));
    control_room_action_->setShortcut(Qt::Key_F11);
    control_room_action_->setCheckable(true);
    connect(control_room_action_, &QAction::toggled, this, &MainWindow::set_control_room_mode);
    view->addAction(signals_dock_->toggleViewAction());
    view->addAction(alarms_dock_->toggleViewAction());
    auto* alarm_keys = view->addAction(tr("Go to the alarm list"));
    alarm_keys->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_L));
    connect(alarm_keys, &QAction::triggered, this, [this] {
        alarms_dock_->show();
        alarm_list_->view()->setFocus();
    });
    context_blur_action_ = view->addAction(tr("Blur context instruments"));
    context_blur_action_->setCheckable(true);
    context_blur_action_->setChecked(board_->context_blur());
    context_blur_action_->setShortcut(Qt::Key_F9);
    connect(context_blur_action_, &QAction::toggled, this, [this](bool on) {
        for (auto* board : boards_) board->set_context_blur(on);
    });
    debug_overlay_action_ = view->addAction(tr("Debug overlay"));
    debug_overlay_action_->setShortcut(Qt::Key_F12);
    debug_overlay_action_->setCheckable(true);
    connect(debug_overlay_action_, &QAction::toggled, this, [this](bool on) {
        for (auto* board : boards_) board->set_debug_overlay(on);
    });
    auto* search = view->addAction(tr("Search signals"));
    search->setShortcut(QKeySequence::Find);
    connect(search, &QAction::triggered, this, [this] {
        signals_dock_->show();
        signals_->search_field()->setFocus();
    });

    auto* help = menuBar()->addMenu(tr("&Help"));
    auto* keys = shortcuts_dock_->toggleViewAction();
    keys->setText(tr("Keyboard shortcuts"));
    keys->setShortcut(Qt::Key_F1);
    help->addAction(keys);

    // The control-room mode hides the menu bar, and with it its actions' shortcuts:
    // the window holds them too, so F11 still leaves the mode and the other keys work.
    for (QMenu* menu : menuBar()->findChildren<QMenu*>()) addActions(menu->actions());
}

void MainWindow::build_status_bar() {
    build_source_status();
    engine_status_ = new QLabel(this);
    statusBar()->addPermanentWidget(engine_status_);
    if (const runtime::Project& project = session_->project(); project.board_generated) {
        // The board is not in the file (runtime/authoring/generated_board.h): say so, and
        // how to keep it, before someone edits a file that does not hold what they see.
        auto* note = new QLabel(
            tr("Board generated (the project has no [[group]]): File > Save project as... or "
               "`fovea new OUT.toml --from %1` keeps it")
                .arg(QString::fromStdString(project.file.filename().string())),
            this);
        note->setObjectName("generated_board_note");
        statusBar()->addPermanentWidget(note);
    }
}

void MainWindow::build_source_status() {
    for (const auto& view : source_status_) {
        statusBar()->removeWidget(view.label);
        delete view.label;
    }
    source_status_.clear();
    for (std::size_t i = 0; i < session_->source_count(); ++i) {
        const std::string_view name = session_->source(i).name();
        auto* label = new QLabel(this);
        label->setToolTip(QString::fromUtf8(name.data(), static_cast<int>(name.size())));
        statusBar()->addWidget(label);
        source_status_.push_back({label});
    }
}

void MainWindow::set_control_room_mode(bool on) {
    if (on == control_room_) return;
    control_room_ = on;
    {
        const QSignalBlocker quiet(control_room_action_);  // called from code as well as F11
        control_room_action_->setChecked(on);
    }
    if (on) {
        state_before_control_room_ = saveState();
        menuBar()->hide();
        showFullScreen();
    } else {
        showNormal();
        menuBar()->show();
        restoreState(state_before_control_room_);
    }
}

void MainWindow::tick() {
    const std::int64_t data_time = session_->engine_stats().data_time_ns;
    board_->tick(data_time);
    board_->set_latency_ms(display_latency_ms(data_time));
    if (view_tabs_) view_tabs_->refresh(session_->alarm_snapshot().get(), session_->alarm_rules());
    alarm_feed_->update(data_time);
    alarm_banner_->refresh();
    alarm_list_->refresh();
    for (const auto& callback : tick_callbacks_) callback(data_time);
    signals_->refresh();
    update_status();
}

double MainWindow::display_latency_ms(std::int64_t shown_data_time) const {
    // How far the newest data on screen lags what the sources are stamping now, in wall
    // time (a simulator at 10x stamps ten data seconds per second).
    double latency = -1.0;
    for (std::size_t i = 0; i < session_->source_count(); ++i) {
        const auto now = session_->source(i).data_time_now();
        if (!now) continue;
        const double lag_ms = static_cast<double>(*now - shown_data_time) * 1e-6;
        latency = std::max(latency, lag_ms / session_speed_);
    }
    return latency;
}

void MainWindow::update_status() {
    const qint64 now = QDateTime::currentMSecsSinceEpoch();
    for (std::size_t i = 0; i < source_status_.size(); ++i) {
        auto& view = source_status_[i];
        if (now - view.last_ms < 1000 && view.last_ms != 0) continue;  // rates once a second
        const adapters::Source& source = session_->source(i);
        const auto s = source.status();
        const double rate = view.last_ms == 0
                                ? 0.0
                                : static_cast<double>(s.samples - view.last_samples) * 1000.0 /
                                      static_cast<double>(now - view.last_ms);
        view.last_samples = s.samples;
        view.last_ms = now;
        QString text = QStringLiteral("%1: %2, %3 samples/s, %4 dropped")
                           .arg(QString::fromUtf8(source.name().data(),
                                                  static_cast<int>(source.name().size())))
                           .arg(QString::fromUtf8(adapters::to_string(s.state).data()))
                           .arg(rate, 0, 'f', 0)
                           .arg(s.dropped);
        if (!s.last_error.empty())
            text += QStringLiteral(", last error: ") + QString::fromStdString(s.last_error);
        view.label->setText(text);
    }
    const auto stats = session_->engine_stats();
    engine_status_->setText(QStringLiteral("data time %1 s, queue dropped %2")
                                .arg(static_cast<double>(stats.data_time_ns) * 1e-9, 0, 'f', 1)
                                .arg(stats.ingest.dropped));
}

void MainWindow::showEvent(QShowEvent* event) {
    if (!settings_restored_) {
        settings_restored_ = true;
        restore_settings();
        inspector_dock_->setVisible(edit_mode());  // a saved layout may hold it open
    }
    QMainWindow::showEvent(event);
}

void MainWindow::closeEvent(QCloseEvent* event) {
    save_settings();
    event->accept();
}

}  // namespace fovea::runtime::app::gui
