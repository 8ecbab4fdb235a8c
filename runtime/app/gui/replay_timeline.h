#pragma once
// The replay timeline under the board: play and pause, seek by dragging, speed from
// 0.1x to 100x and as fast as possible, jump to the previous or next alarm, loop.
// It only shows state and asks: the ReplayController does the replaying.
// Thread contract: GUI thread only.

#include <QWidget>
#include <cstdint>
#include <vector>

class QCheckBox;
class QComboBox;
class QLabel;
class QToolButton;

namespace fovea::runtime::app::gui {

// The track: the replay's span with a tick per alarm activation, a band under them for
// each focused interval of the explore dock's brush, and the position; dragging it
// seeks (on release), clicking jumps.
class TimelineTrack final : public QWidget {
    Q_OBJECT
  public:
    explicit TimelineTrack(QWidget* parent = nullptr);
    void set_range(std::int64_t start_ns, std::int64_t end_ns);
    void set_position(std::int64_t ns);  // ignored while the operator drags
    void set_marks(std::vector<std::int64_t> marks);
    // Data-time spans [from, to] drawn as the band (issue #22 item 4).
    struct Span {
        std::int64_t from_ns = 0, to_ns = 0;
    };
    void set_intervals(std::vector<Span> intervals);
    const std::vector<Span>& intervals() const { return intervals_; }
    std::int64_t position() const { return position_; }
    bool dragging() const { return dragging_; }
    QSize sizeHint() const override { return {400, 28}; }

  Q_SIGNALS:
    void seek_requested(std::int64_t ns);

  protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;

  private:
    std::int64_t time_at(double x) const;
    double x_of(std::int64_t ns) const;

    std::int64_t start_ = 0, end_ = 1;
    std::int64_t position_ = 0;
    std::vector<std::int64_t> marks_;
    std::vector<Span> intervals_;
    bool dragging_ = false;
};

class ReplayTimeline final : public QWidget {
    Q_OBJECT
  public:
    // The speeds offered, in data seconds per wall second; 0 is "max".
    static const std::vector<double>& speeds();

    explicit ReplayTimeline(QWidget* parent = nullptr);
    void set_range(std::int64_t start_ns, std::int64_t end_ns);
    void set_position(std::int64_t ns);
    void set_alarm_marks(std::vector<std::int64_t> activations);
    void set_intervals(std::vector<TimelineTrack::Span> intervals);
    void set_playing(bool playing);
    void set_speed(double speed);
    bool looping() const;
    TimelineTrack& track() { return *track_; }

  Q_SIGNALS:
    void play_toggled(bool play);
    void speed_changed(double speed);
    void seek_requested(std::int64_t ns);
    void previous_alarm_requested();
    void next_alarm_requested();

  private:
    TimelineTrack* track_ = nullptr;
    QToolButton* play_ = nullptr;
    QToolButton* previous_ = nullptr;
    QToolButton* next_ = nullptr;
    QComboBox* speed_ = nullptr;
    QCheckBox* loop_ = nullptr;
    QLabel* time_ = nullptr;
    std::int64_t start_ = 0, end_ = 0;
    bool playing_ = true;
};

}  // namespace fovea::runtime::app::gui
