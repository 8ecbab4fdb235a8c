#pragma once
// `fovea replay PROJECT --log LOG` with a window: the main window of a replay session
// with the timeline under the board. Playing, pausing and speed go to the replay's
// pacer. Seeking ahead fast-forwards the running replay; seeking back starts a fresh
// replay (a new session, so alarms, their states and the history are exactly what they
// were at that time, as in a replay from the start) fast-forwarded to the target, and
// swaps it in behind the same main window (MainWindow::set_session): docks, camera,
// pins, blur and modes stay. The fresh replay starts from the latest engine checkpoint
// (runtime/checkpoint.h) the replays took at least the DOI's settling time before the
// target (and, for a kept one without ring history, the history window), its logs resumed
// from their index, instead of from the log's start. A second replay of the whole log at
// full speed, in the background, finds the log's span and every alarm activation for the
// marks and the jumps, and loads or builds the index (a progress bar in the status bar
// while it plays the logs, another while it builds an index). Kept checkpoints
// (runtime/checkpoint_file.h): before it plays, the scan loads the ones `fovea index
// --project` or an earlier window kept for these logs and project, so the first seek
// starts near its target (a seek ahead too, when a checkpoint lies between the replay and
// the target); without a usable file it takes them while it plays and keeps them.
// Thread contract: GUI thread only (the background scan posts its result to it).

#include <QObject>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "adapters/replay/pacer.h"
#include "runtime/app/replay_setup.h"
#include "runtime/project.h"

class QProgressBar;
class QToolBar;
namespace fovea::runtime {
class Checkpointer;
struct Checkpoint;
struct CheckpointKey;
}  // namespace fovea::runtime

namespace fovea::runtime::app::gui {

class ExploreDock;
class MainWindow;
class ReplayTimeline;

class ReplayController final : public QObject {
    Q_OBJECT
  public:
    // Builds the first replay and its window (not shown); nullptr after printing why.
    static std::unique_ptr<ReplayController> create(runtime::Project project, ReplayLogs logs,
                                                    double speed);
    ~ReplayController() override;

    MainWindow& window() { return *window_; }
    ReplayTimeline& timeline() { return *timeline_; }
    runtime::Session& session() { return *replay_.session; }

    void set_playing(bool playing);
    void set_speed(double speed);  // ReplayPacer::kFullSpeed: as fast as possible
    // Data time (absolute, as the log stamps it).
    void seek(std::int64_t data_ns);
    void next_alarm();
    void previous_alarm();
    // The explore dock's focused intervals (replay_explore.cpp): Ctrl+Shift+Right/Left.
    void next_interval();
    void previous_interval();
    ExploreDock& explore_dock() { return *explore_; }

    // What the background scan found, once it finished.
    bool scanned() const { return scan_done_; }
    const std::vector<std::int64_t>& alarm_marks() const { return marks_; }
    std::int64_t log_start() const { return start_; }
    std::int64_t log_end() const { return end_; }
    // The data time shown (the engine's).
    std::int64_t position();
    // The checkpoint the session shown was restored from (nullopt: it played from the start).
    std::optional<std::int64_t> restored_from() const { return restored_from_; }

  Q_SIGNALS:
    void scan_finished();
    // While the background scan plays the CAN logs at full speed: the part of their bytes
    // read so far (0 to 1; 1 once it has played them all). None for sample logs.
    void scan_progress(double fraction);
    // While the background scan builds the logs' index: the part of their bytes read so
    // far (0 to 1; 1 once it is built).
    void index_progress(double fraction);
    void session_replaced();  // after a backward seek, a loop, or a seek ahead from a checkpoint
    // Before the scan plays: the checkpoints kept for these logs and project, now in use.
    void kept_checkpoints_loaded(int count);

  private:
    ReplayController(runtime::Project project, ReplayLogs logs, double speed);
    bool start_replay(std::optional<std::int64_t> fast_forward_to,
                      std::vector<runtime::Checkpoint> earlier);
    void replace_session(std::int64_t data_ns);
    void start_scan();
    // Scan thread, before its replay starts (`fresh` its session): reads the kept checkpoints
    // and the logs' indexes and posts them to this thread; false without a usable file.
    bool load_kept(runtime::Session& fresh, const runtime::CheckpointKey& key);
    // A checkpoint between the data time shown and `data_ns` that a seek there can restore.
    bool restores_ahead(std::int64_t data_ns);
    // The scan's replay and its index building, posted to this thread: update the status
    // bar's bars.
    void show_scan_progress(double fraction);
    void show_index_progress(double fraction);
    void poll();
    // The Explore dock (View menu, hidden at first) on the replay's logs, linked to the
    // timeline (its intervals, their jumps) and the board (DOI of the brushed signals).
    void link_explore_dock();
    void follow_explore(std::int64_t data_ns);  // each poll: cursor and board DOI
    // The data time the explore links follow: a seek's target from the seek until the
    // replay reaches it, else the position, so that a seek's rush steps the DOI stage
    // with the brush as it is at the target, not at the times it rushes past.
    std::int64_t explore_time();

    runtime::Project project_;
    ReplayLogs logs_;
    double speed_;
    bool playing_ = true;
    std::shared_ptr<adapters::replay::ReplayPacer> pacer_;
    Replay replay_;
    std::unique_ptr<MainWindow> window_;
    QToolBar* bar_ = nullptr;  // holds the timeline
    ReplayTimeline* timeline_ = nullptr;
    ExploreDock* explore_ = nullptr;
    QProgressBar* scan_bar_ = nullptr;   // in the status bar while the scan plays the logs
    QProgressBar* index_bar_ = nullptr;  // in the status bar while the index builds

    std::thread scan_;
    std::atomic<bool> scan_stop_{false};
    std::mutex scan_mutex_;
    runtime::Session* scan_session_ = nullptr;  // while the scan waits (scan_mutex_)
    bool scan_done_ = false;
    std::vector<std::int64_t> marks_;
    std::int64_t start_ = 0, end_ = 0;
    bool replacing_ = false;
    std::unique_ptr<runtime::Checkpointer> checkpointer_;  // of replay_'s session
    std::vector<adapters::can::LogIndex> indexes_;         // of logs_.can_logs, once scanned
    std::optional<std::int64_t> restored_from_;
    std::optional<std::int64_t> seek_target_;  // until the replay reaches it (explore_time())
};

// Loads nothing itself: shows the controller's window and runs Qt until it closes.
int open_replay_window(runtime::Project project, ReplayLogs logs, double speed, int argc,
                       char** argv);

}  // namespace fovea::runtime::app::gui
