#include "runtime/app/gui/explore_window.h"

#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QKeySequence>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QShortcut>
#include <QStatusBar>
#include <QVBoxLayout>
#include <algorithm>

#include <fmt/format.h>

#include "instruments/explore/brush.h"
#include "instruments/explore/intervals.h"
#include "instruments/explore/panel/explore_view.h"
#include "instruments/explore/panel/scatter_view.h"
#include "runtime/app/gui/project_editor.h"
#include "runtime/app/gui/window_app.h"

namespace fovea::runtime::app::gui {

namespace explore = instruments::explore;

namespace {

// The replay window jumps between alarms with Ctrl+Left/Right; focused intervals take
// the same keys with Shift (issue #22 item 4).
const QKeySequence kNextInterval(Qt::CTRL | Qt::SHIFT | Qt::Key_Right);
const QKeySequence kPreviousInterval(Qt::CTRL | Qt::SHIFT | Qt::Key_Left);

}  // namespace

ExploreWindow::ExploreWindow(const runtime::Project& project,
                             std::shared_ptr<const explore::ItemTable> items, QWidget* parent)
    : QMainWindow(parent),
      items_(std::move(items)),
      editor_(std::make_unique<ProjectEditor>(project)) {
    setWindowTitle(QString::fromStdString(
        fmt::format("Fovea explore - {}", project.file.filename().string())));
    view_ = new explore::ExploreView(this);
    setCentralWidget(view_);
    list_ = new QListWidget(this);
    auto* dock = new QDockWidget(tr("Brushes"), this);
    dock->setObjectName("brushes");
    dock->setWidget(list_);
    addDockWidget(Qt::RightDockWidgetArea, dock);
    add_scatter_dock();

    std::vector<explore::NamedBrush> brushes;
    for (const auto& b : project.brushes)
        if (auto node = explore::parse_brush(b.expr))  // the loader checked the syntax
            brushes.push_back({b.name, std::move(*node)});
    view_->set_table(items_);
    view_->set_brushes(std::move(brushes), project.brushes.empty() ? -1 : 0);
    scatter_->set_doi(view_->shared_doi());

    connect(view_, &explore::ExploreView::brushes_changed, this, [this] { refresh_list(); });
    connect(view_, &explore::ExploreView::focus_changed, this, [this] {
        refresh_list();
        refresh_status();
    });
    connect(list_, &QListWidget::currentRowChanged, this, [this](int row) {
        if (!updating_list_) view_->set_current_brush(row);
    });
    auto* remove = new QShortcut(QKeySequence::Delete, list_);
    connect(remove, &QShortcut::activated, this,
            [this] { view_->remove_brush(list_->currentRow()); });

    QMenu* file = menuBar()->addMenu(tr("&File"));
    file->addAction(tr("&Save brushes"), QKeySequence::Save, this, [this] { save_brushes(); });
    file->addAction(tr("&Quit"), QKeySequence::Quit, this, [this] { close(); });
    QMenu* go = menuBar()->addMenu(tr("&Go"));
    auto jump = [this](bool forward) {
        const auto doi = view_->doi();
        if (doi.empty() || !items_ || items_->size() == 0) return;
        const auto intervals = explore::focused_intervals(*items_, doi);
        const std::int64_t now = cursor_ns_.value_or(items_->time(0) - 1);
        const auto next = forward ? explore::next_interval_start(intervals, now, 0)
                                  : explore::previous_interval_start(intervals, now, 0);
        if (!next) return;
        cursor_ns_ = *next;
        view_->set_cursor_time(*next);
        refresh_status();
    };
    go->addAction(tr("&Next focused interval"), kNextInterval, this, [jump] { jump(true); });
    go->addAction(tr("&Previous focused interval"), kPreviousInterval, this,
                  [jump] { jump(false); });
    refresh_list();
    refresh_status();
    resize(1280, 720);
}

ExploreWindow::~ExploreWindow() = default;

// The linked scatterplot: two columns chosen above it, the panel's focus in it, and a
// rectangle dragged on it becoming the panel's brush.
void ExploreWindow::add_scatter_dock() {
    auto* box = new QWidget(this);
    auto* layout = new QVBoxLayout(box);
    auto* row = new QHBoxLayout;
    x_choice_ = new QComboBox(box);
    y_choice_ = new QComboBox(box);
    for (std::size_t c = 0; items_ && c < items_->column_count(); ++c) {
        x_choice_->addItem(QString::fromStdString(items_->name(c)));
        y_choice_->addItem(QString::fromStdString(items_->name(c)));
    }
    row->addWidget(new QLabel(tr("x"), box));
    row->addWidget(x_choice_, 1);
    row->addWidget(new QLabel(tr("y"), box));
    row->addWidget(y_choice_, 1);
    layout->addLayout(row);
    scatter_ = new explore::ScatterView(box);
    layout->addWidget(scatter_, 1);
    scatter_->set_table(items_);
    x_choice_->setCurrentIndex(static_cast<int>(scatter_->x_column()));
    y_choice_->setCurrentIndex(static_cast<int>(scatter_->y_column()));
    auto choose = [this] {
        scatter_->set_columns(static_cast<std::size_t>(std::max(0, x_choice_->currentIndex())),
                              static_cast<std::size_t>(std::max(0, y_choice_->currentIndex())));
    };
    connect(x_choice_, &QComboBox::currentIndexChanged, this, choose);
    connect(y_choice_, &QComboBox::currentIndexChanged, this, choose);
    connect(view_, &explore::ExploreView::focus_changed, this,
            [this] { scatter_->set_doi(view_->shared_doi()); });
    connect(scatter_, &explore::ScatterView::brush_drawn, this,
            [this](const explore::BrushNode& brush, const std::string& name,
                   Qt::KeyboardModifiers modifiers) {
                view_->add_drawn_brush(brush, name, modifiers);
            });
    auto* dock = new QDockWidget(tr("Scatterplot"), this);
    dock->setObjectName("scatterplot");
    dock->setWidget(box);
    addDockWidget(Qt::RightDockWidgetArea, dock);
}

void ExploreWindow::refresh_list() {
    updating_list_ = true;
    list_->clear();
    for (const auto& b : view_->brushes()) list_->addItem(QString::fromStdString(b.name));
    list_->setCurrentRow(view_->current_brush());
    updating_list_ = false;
}

void ExploreWindow::refresh_status() {
    statusBar()->showMessage(status_text());
}

QString ExploreWindow::status_text() const {
    std::string text = fmt::format("{} items of {} signals", items_ ? items_->size() : 0,
                                   items_ ? items_->column_count() : 0);
    const auto doi = view_->doi();
    if (view_->current_brush() >= 0 && !doi.empty()) {
        const auto intervals = explore::focused_intervals(*items_, doi);
        std::int64_t focused_ns = 0;
        for (const auto& i : intervals) focused_ns += i.to_ns - i.from_ns + items_->period_ns();
        text += fmt::format("; '{}': {} focused intervals, {:.1f} s in focus",
                            view_->brushes()[static_cast<std::size_t>(view_->current_brush())].name,
                            intervals.size(), static_cast<double>(focused_ns) * 1e-9);
    }
    if (cursor_ns_)
        text += fmt::format("; cursor at {:.3f} s", static_cast<double>(*cursor_ns_) * 1e-9);
    return QString::fromStdString(text);
}

std::vector<models::display::BrushConfig> ExploreWindow::brush_tables() const {
    std::vector<models::display::BrushConfig> out;
    const auto& original = editor_->project().brushes;
    for (const auto& b : view_->brushes()) {
        const std::string expr = explore::format_brush(b.node);
        // An unchanged brush stays the table it was, where it was.
        const auto same = std::find_if(original.begin(), original.end(), [&](const auto& o) {
            const auto node = explore::parse_brush(o.expr);
            return o.name == b.name && node && explore::format_brush(*node) == expr;
        });
        if (same != original.end()) {
            out.push_back(*same);
            continue;
        }
        out.emplace_back();
        out.back().name = b.name;
        out.back().expr = expr;
    }
    return out;
}

bool ExploreWindow::save_brushes() {
    editor_->replace_brushes(brush_tables());
    const auto saved = editor_->save();
    if (saved) {
        statusBar()->showMessage(
            tr("Brushes saved to %1").arg(QString::fromStdString(editor_->project().file.string())),
            5000);
        return true;
    }
    const QString message = QString::fromStdString(saved.error().str());
    statusBar()->showMessage(message);
    if (QGuiApplication::platformName() != "offscreen")
        QMessageBox::warning(this, tr("Save brushes"), message);
    return false;
}

int run_explore_window(const runtime::Project& project,
                       std::shared_ptr<const explore::ItemTable> items, int argc, char** argv) {
    const auto app = make_application(argc, argv);
    ExploreWindow window(project, std::move(items));
    window.show();
    return app->exec();
}

}  // namespace fovea::runtime::app::gui
