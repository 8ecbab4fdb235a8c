#include "runtime/app/gui/explore_dock.h"

#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "instruments/explore/brush.h"
#include "instruments/explore/panel/explore_view.h"
#include "runtime/app/gui/main_window.h"
#include "runtime/app/history_items.h"

namespace fovea::runtime::app::gui {

namespace explore = instruments::explore;

namespace {

// The signals every [[brush]] names, in order, each once.
std::vector<std::string> brushes_signals(const runtime::Project& project) {
    std::vector<std::string> out;
    for (const auto& b : project.brushes)
        if (const auto node = explore::parse_brush(b.expr))  // the loader checked the syntax
            for (std::string& s : explore::brush_signals(*node))
                if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(std::move(s));
    return out;
}

}  // namespace

ExploreDock::ExploreDock(const runtime::Project& project, const models::SignalRegistry& registry,
                         ItemBuilder builder, QWidget* parent)
    : QWidget(parent), builder_(std::move(builder)) {
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    view_ = new explore::ExploreView(this);
    layout->addWidget(view_, 1);
    auto* side = new QVBoxLayout;
    layout->addLayout(side);
    side->addWidget(new QLabel(tr("Brush"), this));
    brush_choice_ = new QComboBox(this);
    side->addWidget(brush_choice_);
    side->addWidget(new QLabel(tr("Axes (checked signals)"), this));
    signals_ = new QListWidget(this);
    signals_->setMinimumWidth(180);
    side->addWidget(signals_, 1);
    auto* rate_row = new QHBoxLayout;
    rate_ = new QDoubleSpinBox(this);
    rate_->setRange(0.1, 1000.0);
    rate_->setDecimals(1);
    rate_->setValue(10.0);
    rate_->setSuffix(tr(" Hz"));
    rate_->setToolTip(tr("Grid rate of the items (fovea explore --rate)"));
    rate_row->addWidget(rate_);
    refresh_ = new QPushButton(tr("Refresh"), this);
    refresh_->setToolTip(tr("Build the items again from the source"));
    rate_row->addWidget(refresh_);
    side->addLayout(rate_row);
    status_ = new QLabel(this);
    status_->setWordWrap(true);
    status_->setMaximumWidth(220);
    side->addWidget(status_);

    fill_brushes(project);
    fill_signal_list(project, registry);

    // Checking several signals in a row makes one build, once the operator pauses.
    auto* settle = new QTimer(this);
    settle->setSingleShot(true);
    settle->setInterval(400);
    connect(settle, &QTimer::timeout, this, &ExploreDock::rebuild);
    connect(signals_, &QListWidget::itemChanged, this, [this, settle] {
        if (!updating_) settle->start();
    });
    connect(rate_, &QDoubleSpinBox::valueChanged, this, [settle] { settle->start(); });
    connect(refresh_, &QPushButton::clicked, this, &ExploreDock::rebuild);
    connect(view_, &explore::ExploreView::brushes_changed, this,
            [this] { refresh_brush_choice(); });
    connect(view_, &explore::ExploreView::focus_changed, this, [this] {
        refresh_brush_choice();
        update_focus();
    });
    connect(brush_choice_, &QComboBox::currentIndexChanged, this, [this](int index) {
        if (!updating_) view_->set_current_brush(index);
    });
}

void ExploreDock::showEvent(QShowEvent* event) {
    QWidget::showEvent(event);
    if (!asked_) rebuild();  // a hidden dock costs no replay of the logs
}

ExploreDock::~ExploreDock() {
    // Closing never waits for a long build: it stops at its next check (its result
    // would be posted to a dock that is gone).
    if (worker_.joinable()) {
        worker_.request_stop();
        worker_.join();
    }
}

void ExploreDock::fill_brushes(const runtime::Project& project) {
    std::vector<explore::NamedBrush> brushes;
    for (const auto& b : project.brushes)
        if (auto node = explore::parse_brush(b.expr)) brushes.push_back({b.name, std::move(*node)});
    view_->set_brushes(std::move(brushes), project.brushes.empty() ? -1 : 0);
    refresh_brush_choice();
}

void ExploreDock::fill_signal_list(const runtime::Project& project,
                                   const models::SignalRegistry& registry) {
    std::vector<std::string> chosen = brushes_signals(project);
    if (chosen.empty() && !project.groups.empty()) chosen = project.groups.front().signals;
    updating_ = true;
    for (models::SignalId id = 0; id < registry.size(); ++id) {
        auto* item = new QListWidgetItem(QString::fromStdString(registry.info(id).name), signals_);
        item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
        item->setCheckState(Qt::Unchecked);
    }
    updating_ = false;
    set_chosen_signals(chosen);
}

std::vector<std::string> ExploreDock::chosen_signals() const {
    std::vector<std::string> out;
    for (int row = 0; row < signals_->count(); ++row)
        if (signals_->item(row)->checkState() == Qt::Checked)
            out.push_back(signals_->item(row)->text().toStdString());
    return out;
}

void ExploreDock::set_chosen_signals(const std::vector<std::string>& names) {
    updating_ = true;
    for (int row = 0; row < signals_->count(); ++row) {
        QListWidgetItem* item = signals_->item(row);
        const bool chosen =
            std::find(names.begin(), names.end(), item->text().toStdString()) != names.end();
        item->setCheckState(chosen ? Qt::Checked : Qt::Unchecked);
    }
    updating_ = false;
}

void ExploreDock::set_rate_hz(double hz) {
    const QSignalBlocker quiet(rate_);
    rate_->setValue(hz);
}

void ExploreDock::rebuild() {
    asked_ = true;
    if (worker_.joinable() && !build_done_) {
        rebuild_pending_ = true;  // one more build once this one is in
        return;
    }
    if (worker_.joinable()) worker_.join();
    const std::vector<std::string> signals = chosen_signals();
    if (signals.empty()) {
        items_.reset();
        view_->set_table(nullptr);
        build_message_ = tr("check the signals to explore");
        update_focus();
        return;
    }
    const auto period_ns =
        std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(1e9 / rate_->value())));
    const std::uint64_t generation = ++generation_;
    build_message_ = tr("building the items of %1 signals...").arg(signals.size());
    status_->setText(status_text());
    build_done_ = false;
    worker_ = std::jthread(
        [this, builder = builder_, signals, period_ns, generation](std::stop_token cancel) {
            auto built = builder(signals, period_ns, cancel);
            build_done_ = true;
            QMetaObject::invokeMethod(
                this,
                [this, generation, built = std::move(built)]() mutable {
                    finish_build(generation, std::move(built));
                },
                Qt::QueuedConnection);
        });
}

void ExploreDock::finish_build(std::uint64_t generation,
                               models::Expected<explore::ItemTable, std::string> built) {
    if (generation == generation_) {
        if (built) {
            items_ = std::make_shared<const explore::ItemTable>(std::move(*built));
            view_->set_table(items_);
            build_message_.clear();
        } else {
            build_message_ = QString::fromStdString(built.error());
        }
        update_focus();
        Q_EMIT items_built();
    }
    if (rebuild_pending_) {
        rebuild_pending_ = false;
        rebuild();
    }
}

void ExploreDock::refresh_brush_choice() {
    updating_ = true;
    brush_choice_->clear();
    for (const auto& b : view_->brushes()) brush_choice_->addItem(QString::fromStdString(b.name));
    brush_choice_->setCurrentIndex(view_->current_brush());
    updating_ = false;
}

void ExploreDock::update_focus() {
    const auto doi = view_->doi();
    intervals_ = items_ && !doi.empty() ? explore::focused_intervals(*items_, doi)
                                        : std::vector<explore::FocusedInterval>{};
    status_->setText(status_text());
    Q_EMIT focus_changed();
}

std::vector<std::string> ExploreDock::brushed_signals() const {
    const int current = view_->current_brush();
    if (current < 0) return {};
    return explore::brush_signals(view_->brushes()[static_cast<std::size_t>(current)].node);
}

float ExploreDock::doi_at(std::int64_t t_ns) const {
    if (!items_ || intervals_.empty()) return 0.0f;
    if (!explore::interval_at(intervals_, items_->period_ns(), t_ns)) return 0.0f;
    const auto item = items_->item_at(t_ns);
    const auto doi = view_->doi();
    return item && *item < doi.size() ? doi[*item] : 0.0f;
}

void ExploreDock::set_cursor_time(std::int64_t t_ns) {
    if (cursor_ns_ == t_ns) return;  // the replay polls it, paused or not
    cursor_ns_ = t_ns;
    view_->set_cursor_time(t_ns);
}

QString ExploreDock::status_text() const {
    if (!build_message_.isEmpty()) return build_message_;
    if (!items_) return {};
    std::string text =
        fmt::format("{} items of {} signals", items_->size(), items_->column_count());
    if (view_->current_brush() >= 0 && !view_->doi().empty())
        text += fmt::format("; {} focused intervals", intervals_.size());
    return QString::fromStdString(text);
}

ExploreDock* add_explore_dock(MainWindow& window, ItemBuilder builder) {
    const runtime::SessionView& session = window.session();
    auto* dock = new ExploreDock(session.project(), session.registry(), std::move(builder));
    window.add_view_panel(QObject::tr("Explore"), dock, Qt::BottomDockWidgetArea)->hide();
    return dock;
}

ExploreDock* add_history_explore_dock(MainWindow& window) {
    // A live window keeps its session for its whole life (no seek swaps it).
    const runtime::SessionView& session = window.session();
    return add_explore_dock(
        window, [&session](const std::vector<std::string>& signals, std::int64_t period_ns,
                           std::stop_token) { return history_items(session, signals, period_ns); });
}

}  // namespace fovea::runtime::app::gui
