#include "runtime/app/gui/replay_window.h"

#include <QAction>
#include <QApplication>
#include <QMainWindow>
#include <QProgressBar>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>

#include <fmt/format.h>

#include "adapters/can/log_index_file.h"
#include "adapters/can/log_source.h"
#include "runtime/alarms/journal.h"
#include "runtime/app/cli.h"
#include "runtime/app/gui/main_window.h"
#include "runtime/app/gui/replay_timeline.h"
#include "runtime/app/gui/window_app.h"
#include "runtime/app/gui/window_setup.h"
#include "runtime/app/replay_checkpoints.h"
#include "runtime/checkpoint.h"
#include "runtime/checkpoint_file.h"
#include "runtime/session.h"

namespace fovea::runtime::app::gui {

namespace {

using adapters::replay::ReplayPacer;

// Collects the data time of every annunciated activation.
class ActivationTimes final : public alarms::JournalListener {
  public:
    void on_journal(const alarms::JournalEntry& entry) override {
        if (entry.event == alarms::JournalEvent::Activate &&
            entry.to == alarms::AlarmState::Unacknowledged)
            times.push_back(entry.t_ns);
    }
    std::vector<std::int64_t> times;
};

constexpr std::int64_t kSecond = 1'000'000'000;

// The scan's index building as the part of the logs' bytes read (a log's index is built,
// and its reading reported, only when no valid one is kept): at most ten reports a second
// while reading, and one at the end of every log whose index was built.
class IndexProgress {
  public:
    IndexProgress(const std::vector<std::filesystem::path>& logs,
                  std::function<void(double)> report)
        : report_(std::move(report)) {
        for (const auto& log : logs) {
            std::error_code no_size;
            const std::uint64_t size = std::filesystem::file_size(log, no_size);
            sizes_.push_back(no_size ? 0 : size);
            total_ += sizes_.back();
        }
    }
    void read(std::uint64_t bytes) {  // in the current log
        built_ = true;
        const auto now = std::chrono::steady_clock::now();
        if (now - last_ < std::chrono::milliseconds(100)) return;
        last_ = now;
        report_(fraction(done_ + bytes));
    }
    void next_log() {
        if (current_ < sizes_.size()) done_ += sizes_[current_++];
        if (built_) report_(fraction(done_));
        built_ = false;
    }

  private:
    double fraction(std::uint64_t bytes) const {
        return total_ == 0
                   ? 1.0
                   : std::min(1.0, static_cast<double>(bytes) / static_cast<double>(total_));
    }
    std::function<void(double)> report_;
    std::vector<std::uint64_t> sizes_;
    std::uint64_t total_ = 0, done_ = 0;
    std::size_t current_ = 0;
    bool built_ = false;
    std::chrono::steady_clock::time_point last_{};
};

// Waits until the scan's `session` has played its logs or `stop()` holds, reporting
// every 100 ms the part of the CAN logs' `total` bytes that `can` has read, and 1 once
// they are all played. No reports for a replay of sample logs (`can` null).
void wait_reporting(runtime::Session& session, const adapters::can::LogSource* can,
                    std::uint64_t total, const std::function<void(double)>& report,
                    const std::function<bool()>& stop) {
    const auto part = [total](std::uint64_t bytes) {
        return total == 0 ? 1.0
                          : std::min(1.0, static_cast<double>(bytes) / static_cast<double>(total));
    };
    while (!session.wait_finished(std::chrono::steady_clock::now() + std::chrono::milliseconds(100),
                                  stop))
        if (can) report(part(can->stats().bytes_read));
    if (can && !stop()) report(1.0);
}

// `bar` in `window`'s status bar at `fraction`; made by its first report.
void show_status_progress(QMainWindow& window, QProgressBar*& bar, const QString& name,
                          const QString& format, double fraction) {
    if (!bar) {
        bar = new QProgressBar(&window);
        bar->setObjectName(name);
        bar->setRange(0, 1000);
        bar->setFormat(format);
        bar->setMaximumWidth(240);
        window.statusBar()->addPermanentWidget(bar);
    }
    bar->setValue(static_cast<int>(std::lround(fraction * 1000)));
    bar->show();
}

// How long before a seek's target the restored checkpoint lies at least. A checkpoint's DOI
// was smoothed with the focus of its time (pins, pointer); from any start a DOI lands on
// its target exactly (doi_engine.cpp: within 1/1000, at most max_rate per second) after a
// full swing at max_rate and about ln(1000) ~ 7 of its slower time constant.
std::int64_t doi_settle_ns(const doi::DoiSettings& doi) {
    const double swing_s = doi.max_rate > 0 ? 1.0 / doi.max_rate : 0.0;
    return static_cast<std::int64_t>(swing_s * 1e9) + 7 * std::max(doi.rise_ns, doi.fall_ns);
}

// A checkpoint every 10 s of data time, holding what the board and the overview draw.
runtime::Checkpointer::Options checkpoint_options(const runtime::Project& project) {
    return {.every_ns = 10 * kSecond, .history_ns = runtime::history_window(project)};
}

// The latest of `all` that a seek to `target` can restore: at least the DOI's settling time
// before it, and far enough before it that the rings hold the history window at the target
// (a kept checkpoint has no history of its own).
const runtime::Checkpoint* restorable(const std::vector<runtime::Checkpoint>& all,
                                      std::int64_t target, const runtime::Project& project) {
    const std::int64_t window = runtime::history_window(project);
    for (auto it = all.rbegin(); it != all.rend(); ++it)
        if (it->t_ns <= target - std::max(doi_settle_ns(project.doi), window - it->history_ns))
            return &*it;
    return nullptr;
}

}  // namespace

ReplayController::ReplayController(runtime::Project project, ReplayLogs logs, double speed)
    : project_(std::move(project)), logs_(std::move(logs)), speed_(speed) {}

std::unique_ptr<ReplayController> ReplayController::create(runtime::Project project,
                                                           ReplayLogs logs, double speed) {
    std::unique_ptr<ReplayController> c(
        new ReplayController(std::move(project), std::move(logs), speed));
    if (!c->start_replay(std::nullopt, {})) return nullptr;
    c->window_ = make_main_window(*c->replay_.session);
    if (!c->window_) return nullptr;
    c->window_->set_data_speed(speed);

    c->bar_ = new QToolBar(QObject::tr("Replay"), c->window_.get());
    c->bar_->setObjectName(QStringLiteral("replay timeline"));
    c->bar_->setMovable(false);
    c->timeline_ = new ReplayTimeline(c->bar_);
    c->bar_->addWidget(c->timeline_);
    c->window_->addToolBar(Qt::BottomToolBarArea, c->bar_);
    c->timeline_->set_speed(speed);
    ReplayController* self = c.get();
    connect(c->timeline_, &ReplayTimeline::play_toggled, self, &ReplayController::set_playing);
    connect(c->timeline_, &ReplayTimeline::speed_changed, self, &ReplayController::set_speed);
    connect(c->timeline_, &ReplayTimeline::seek_requested, self, &ReplayController::seek);
    connect(c->timeline_, &ReplayTimeline::next_alarm_requested, self,
            &ReplayController::next_alarm);
    connect(c->timeline_, &ReplayTimeline::previous_alarm_requested, self,
            &ReplayController::previous_alarm);
    auto key = [self](const QKeySequence& keys, auto slot) {
        auto* action = new QAction(self->bar_);
        action->setShortcut(keys);
        action->setShortcutContext(Qt::WindowShortcut);
        connect(action, &QAction::triggered, self, slot);
        self->bar_->addAction(action);
    };
    key(QKeySequence(Qt::Key_Space), [self] { self->set_playing(!self->playing_); });
    key(QKeySequence(Qt::CTRL | Qt::Key_Right), [self] { self->next_alarm(); });
    key(QKeySequence(Qt::CTRL | Qt::Key_Left), [self] { self->previous_alarm(); });
    c->link_explore_dock();

    auto* timer = new QTimer(self);
    connect(timer, &QTimer::timeout, self, &ReplayController::poll);
    timer->start(100);
    c->replay_.session->start();
    c->start_scan();
    return c;
}

ReplayController::~ReplayController() {
    scan_stop_ = true;
    {
        const std::lock_guard lock(scan_mutex_);
        if (scan_session_) scan_session_->wake();
    }
    if (scan_.joinable()) scan_.join();
    explore_ = nullptr;  // the dock's signals while the window closes link nothing
    window_.reset();     // before its session
    if (replay_.session) replay_.session->stop();
}

bool ReplayController::start_replay(std::optional<std::int64_t> fast_forward_to,
                                    std::vector<runtime::Checkpoint> earlier) {
    pacer_ = std::make_shared<ReplayPacer>(speed_);
    pacer_->set_paused(!playing_);
    if (fast_forward_to) pacer_->fast_forward_to(*fast_forward_to);
    const runtime::Checkpoint* from = fast_forward_to && !indexes_.empty()
                                          ? restorable(earlier, *fast_forward_to, project_)
                                          : nullptr;
    ReplayLogs logs = logs_;
    if (from) logs.resume = adapters::can::LogResume{from->t_ns, indexes_};
    auto made = make_replay(project_, logs, pacer_);
    if (!made) {
        fmt::print(stderr, "{}", made.error().str());
        return false;
    }
    replay_ = std::move(*made);
    if (!replay_.warnings.empty()) fmt::print(stderr, "{}", replay_.warnings.str());
    if (from) runtime::restore_checkpoint(*replay_.session, *from);
    restored_from_ = from ? std::optional(from->t_ns) : std::nullopt;
    // Before `earlier`, which holds `from`, moves.
    runtime::Checkpointer::Options options = checkpoint_options(project_);
    if (from) options.rings_from_ns = from->t_ns - from->history_ns;
    checkpointer_ =
        std::make_unique<runtime::Checkpointer>(*replay_.session, options, std::move(earlier));
    replay_.session->engine().add_observer(*checkpointer_);
    return true;
}

// The whole log at full speed through the same engine and alarms, on a thread of its
// own: the span and the activations are then exactly what the replay will show.
void ReplayController::start_scan() {
    scan_ = std::thread([this] {
        auto pacer = std::make_shared<ReplayPacer>(ReplayPacer::kFullSpeed);
        auto made = make_replay(project_, logs_, pacer);
        if (!made) return;
        // Sample logs have no index, so no checkpoints to keep either.
        std::optional<runtime::CheckpointKey> key;
        if (!logs_.can_logs.empty())
            if (auto made_key = replay_key(project_, logs_)) key = std::move(*made_key);
        const bool kept_current = key && load_kept(*made->session, *key);
        runtime::Checkpointer taking(*made->session, runtime::kept_checkpoint_options());
        if (key && !kept_current) made->session->engine().add_observer(taking);
        ActivationTimes activations;
        made->session->alarms().add_listener(activations);
        made->session->start();
        {
            const std::lock_guard lock(scan_mutex_);
            scan_session_ = made->session.get();
        }
        std::uint64_t total = 0;
        for (const auto& log : logs_.can_logs) {
            std::error_code no_size;
            const std::uint64_t size = std::filesystem::file_size(log, no_size);
            if (!no_size) total += size;
        }
        wait_reporting(
            *made->session, made->can, total,
            [this](double fraction) {
                QMetaObject::invokeMethod(
                    this, [this, fraction] { show_scan_progress(fraction); }, Qt::QueuedConnection);
            },
            [this] { return scan_stop_.load(); });
        {
            const std::lock_guard lock(scan_mutex_);
            scan_session_ = nullptr;
        }
        made->session->stop();
        if (scan_stop_) return;
        const std::int64_t start = pacer->start().value_or(0);
        const std::int64_t end = std::max(start, made->session->engine().data_time());
        // The logs' index, for seeks from a checkpoint (none: they replay from the start).
        std::vector<adapters::can::LogIndex> indexes;
        IndexProgress progress(logs_.can_logs, [this](double fraction) {
            QMetaObject::invokeMethod(
                this, [this, fraction] { show_index_progress(fraction); }, Qt::QueuedConnection);
        });
        for (const auto& log : logs_.can_logs) {
            auto kept = adapters::can::load_or_build_index(
                log, [&progress](std::uint64_t bytes) { progress.read(bytes); });
            if (!kept || scan_stop_) {
                indexes.clear();
                break;
            }
            indexes.push_back(std::move(kept->index));
            progress.next_log();
        }
        if (scan_stop_) return;
        if (key && !kept_current && !indexes.empty())
            if (auto file =
                    runtime::keep_checkpoints(logs_.can_logs.front(), *key, {start, taking.all()});
                !file)
                fmt::print(stderr, "fovea replay: {}\n", file.error().str());
        QMetaObject::invokeMethod(
            this,
            [this, start, end, times = std::move(activations.times),
             indexes = std::move(indexes)]() mutable {
                start_ = start;
                end_ = end;
                marks_ = std::move(times);
                indexes_ = std::move(indexes);
                scan_done_ = true;
                if (scan_bar_) scan_bar_->hide();
                if (index_bar_) index_bar_->hide();
                timeline_->set_range(start_, end_);
                timeline_->set_alarm_marks(marks_);
                Q_EMIT scan_finished();
            },
            Qt::QueuedConnection);
    });
}

bool ReplayController::load_kept(runtime::Session& fresh, const runtime::CheckpointKey& key) {
    auto read = runtime::read_checkpoints(logs_.can_logs.front(), key, fresh);
    if (!read.refused.empty())
        fmt::print(stderr, "fovea replay: {}; the scan keeps new ones\n", read.refused);
    if (!read.kept) return false;
    // Kept indexes only: one to build waits for the scan, which shows its progress.
    std::vector<adapters::can::LogIndex> indexes;
    for (const auto& log : logs_.can_logs) {
        std::error_code no_file;
        if (!std::filesystem::exists(adapters::can::index_beside(log), no_file) &&
            !std::filesystem::exists(adapters::can::index_in_cache(log), no_file))
            return false;
        auto index = adapters::can::load_or_build_index(log);
        if (!index) return false;
        indexes.push_back(std::move(index->index));
    }
    QMetaObject::invokeMethod(
        this,
        [this, indexes = std::move(indexes),
         checkpoints = std::move(read.kept->checkpoints)]() mutable {
            if (indexes_.empty()) indexes_ = std::move(indexes);
            const auto count = static_cast<int>(checkpoints.size());
            checkpointer_->add(std::move(checkpoints));
            Q_EMIT kept_checkpoints_loaded(count);
        },
        Qt::QueuedConnection);
    return true;
}

void ReplayController::show_scan_progress(double fraction) {
    if (scan_done_) return;
    show_status_progress(*window_, scan_bar_, QStringLiteral("scan progress"),
                         tr("scanning the log: %p%"), fraction);
    Q_EMIT scan_progress(fraction);
}

void ReplayController::show_index_progress(double fraction) {
    if (scan_done_) return;
    if (scan_bar_) scan_bar_->hide();  // its replay is done: the index builds now
    show_status_progress(*window_, index_bar_, QStringLiteral("index progress"),
                         tr("indexing the log: %p%"), fraction);
    Q_EMIT index_progress(fraction);
}

std::int64_t ReplayController::position() {
    return replay_.session->engine().data_time();
}

void ReplayController::poll() {
    if (replacing_) return;
    timeline_->set_position(position());
    follow_explore(explore_time());
    if (replay_.session->finished() && timeline_->looping() && scan_done_) seek(start_);
}

void ReplayController::set_playing(bool playing) {
    playing_ = playing;
    pacer_->set_paused(!playing);
    timeline_->set_playing(playing);
}

void ReplayController::set_speed(double speed) {
    speed_ = speed;
    pacer_->set_speed(speed);
    window_->set_data_speed(speed);
    timeline_->set_speed(speed);
}

void ReplayController::seek(std::int64_t data_ns) {
    if (scan_done_) data_ns = std::clamp(data_ns, start_, end_);
    if (data_ns > position() && !replay_.session->finished() && !restores_ahead(data_ns)) {
        // The board's brushed signals as at the target first: the rush steps the DOI
        // stage with them (paused, it takes no later step).
        seek_target_ = data_ns;
        follow_explore(data_ns);
        pacer_->fast_forward_to(data_ns);  // ahead: the running replay rushes there
        return;
    }
    // Back (or after the end, or ahead past a checkpoint): a fresh replay from the latest
    // checkpoint before the target (else from the start of the log) rushes to the target,
    // outside the event that asked.
    if (replacing_) return;
    replacing_ = true;
    QTimer::singleShot(0, this, [this, data_ns] { replace_session(data_ns); });
}

bool ReplayController::restores_ahead(std::int64_t data_ns) {
    if (indexes_.empty()) return false;
    const std::vector<runtime::Checkpoint> all = checkpointer_->all();  // `from` points into it
    const runtime::Checkpoint* from = restorable(all, data_ns, project_);
    return from && from->t_ns > position();
}

void ReplayController::replace_session(std::int64_t data_ns) {
    auto previous_pacer = pacer_;
    Replay previous = std::move(replay_);
    // Observes the previous session until it stops; its checkpoints serve the new one.
    auto previous_checkpointer = std::move(checkpointer_);
    const auto previous_restored_from = restored_from_;
    if (!start_replay(data_ns, previous_checkpointer->all())) {
        replay_ = std::move(previous);
        pacer_ = std::move(previous_pacer);
        checkpointer_ = std::move(previous_checkpointer);
        restored_from_ = previous_restored_from;
        replacing_ = false;
        return;
    }
    // The brushed signals as at the target, then the window, so the new session starts
    // from its pins, pointer and brush; it lets go of the previous one.
    seek_target_ = data_ns;
    follow_explore(data_ns);
    window_->set_session(*replay_.session);
    replay_.session->start();
    previous.session->stop();
    previous.session.reset();
    replacing_ = false;
    timeline_->set_position(data_ns);
    Q_EMIT session_replaced();
}

void ReplayController::next_alarm() {
    const std::int64_t now = position();
    const auto it = std::upper_bound(marks_.begin(), marks_.end(), now + kSecond / 2);
    if (it != marks_.end()) seek(*it);
}

void ReplayController::previous_alarm() {
    // One second of grace, so a second press goes to the one before.
    const std::int64_t now = position();
    const auto it = std::lower_bound(marks_.begin(), marks_.end(), now - kSecond);
    if (it != marks_.begin()) seek(*std::prev(it));
}

int open_replay_window(runtime::Project project, ReplayLogs logs, double speed, int argc,
                       char** argv) {
    const auto app = make_application(argc, argv);
    auto controller = ReplayController::create(std::move(project), std::move(logs), speed);
    if (!controller) return kInputError;
    controller->window().show();
    const int code = app->exec();
    controller.reset();
    return code;
}

}  // namespace fovea::runtime::app::gui
