#include "runtime/app/gui/replay_timeline.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QToolButton>
#include <algorithm>

#include "runtime/app/gui/palette.h"

namespace fovea::runtime::app::gui {

namespace {
QString seconds_text(std::int64_t ns) {
    return QString::number(static_cast<double>(ns) * 1e-9, 'f', 1) + " s";
}
}  // namespace

TimelineTrack::TimelineTrack(QWidget* parent) : QWidget(parent) {
    setMinimumHeight(24);
    setCursor(Qt::PointingHandCursor);
}

void TimelineTrack::set_range(std::int64_t start_ns, std::int64_t end_ns) {
    start_ = start_ns;
    end_ = std::max(end_ns, start_ns + 1);
    update();
}

void TimelineTrack::set_position(std::int64_t ns) {
    if (dragging_) return;
    position_ = std::clamp(ns, start_, end_);
    update();
}

void TimelineTrack::set_marks(std::vector<std::int64_t> marks) {
    marks_ = std::move(marks);
    update();
}

void TimelineTrack::set_intervals(std::vector<Span> intervals) {
    intervals_ = std::move(intervals);
    update();
}

double TimelineTrack::x_of(std::int64_t ns) const {
    const double f = static_cast<double>(ns - start_) / static_cast<double>(end_ - start_);
    return 6.0 + f * (width() - 12.0);
}

std::int64_t TimelineTrack::time_at(double x) const {
    const double f = std::clamp((x - 6.0) / std::max(1.0, width() - 12.0), 0.0, 1.0);
    return start_ + static_cast<std::int64_t>(f * static_cast<double>(end_ - start_));
}

void TimelineTrack::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    const double mid = height() / 2.0;
    p.setPen(QPen(Colours::context(), 3, Qt::SolidLine, Qt::RoundCap));
    p.drawLine(QPointF(6, mid), QPointF(width() - 6, mid));
    // Focused intervals: a band under the alarm ticks, at least 2 px wide so a short one
    // stays visible on a long log.
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(36, 122, 222));  // the explore panel's focus (PlotStyle::focus_sparse)
    for (const Span& span : intervals_) {
        const double from = x_of(span.from_ns), to = x_of(span.to_ns);
        p.drawRect(QRectF(from, mid + 4, std::max(2.0, to - from), 5));
    }
    p.setPen(QPen(Colours::medium(), 2));  // an alarm activation: a tick above and below the track
    for (std::int64_t m : marks_) {
        const double x = x_of(m);
        p.drawLine(QPointF(x, mid - 8), QPointF(x, mid + 8));
    }
    p.setPen(QPen(Colours::text(), 2));
    p.setBrush(Colours::panel());
    p.drawEllipse(QPointF(x_of(position_), mid), 6, 6);
}

void TimelineTrack::mousePressEvent(QMouseEvent* event) {
    if (event->button() != Qt::LeftButton) return;
    dragging_ = true;
    position_ = time_at(event->position().x());
    update();
}

void TimelineTrack::mouseMoveEvent(QMouseEvent* event) {
    if (!dragging_) return;
    position_ = time_at(event->position().x());
    update();
}

void TimelineTrack::mouseReleaseEvent(QMouseEvent* event) {
    if (!dragging_ || event->button() != Qt::LeftButton) return;
    dragging_ = false;
    position_ = time_at(event->position().x());
    Q_EMIT seek_requested(position_);
}

const std::vector<double>& ReplayTimeline::speeds() {
    static const std::vector<double> kSpeeds{0.1, 0.25, 0.5, 1, 2, 5, 10, 20, 50, 100, 0};
    return kSpeeds;
}

ReplayTimeline::ReplayTimeline(QWidget* parent) : QWidget(parent) {
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(6, 2, 6, 2);
    previous_ = new QToolButton(this);
    previous_->setText(QStringLiteral("|< alarm"));
    previous_->setToolTip(tr("Previous alarm (Ctrl+Left)"));
    play_ = new QToolButton(this);
    play_->setToolTip(tr("Play / pause (Space)"));
    next_ = new QToolButton(this);
    next_->setText(QStringLiteral("alarm >|"));
    next_->setToolTip(tr("Next alarm (Ctrl+Right)"));
    track_ = new TimelineTrack(this);
    time_ = new QLabel(this);
    time_->setMinimumWidth(130);
    speed_ = new QComboBox(this);
    for (double s : speeds()) speed_->addItem(s == 0 ? tr("max") : QStringLiteral("%1x").arg(s), s);
    speed_->setCurrentIndex(3);
    speed_->setToolTip(tr("Replay speed"));
    loop_ = new QCheckBox(tr("loop"), this);
    layout->addWidget(previous_);
    layout->addWidget(play_);
    layout->addWidget(next_);
    layout->addWidget(track_, 1);
    layout->addWidget(time_);
    layout->addWidget(speed_);
    layout->addWidget(loop_);
    set_playing(true);

    connect(play_, &QToolButton::clicked, this, [this] { Q_EMIT play_toggled(!playing_); });
    connect(previous_, &QToolButton::clicked, this, &ReplayTimeline::previous_alarm_requested);
    connect(next_, &QToolButton::clicked, this, &ReplayTimeline::next_alarm_requested);
    connect(track_, &TimelineTrack::seek_requested, this, &ReplayTimeline::seek_requested);
    connect(speed_, &QComboBox::currentIndexChanged, this,
            [this](int i) { Q_EMIT speed_changed(speed_->itemData(i).toDouble()); });
}

void ReplayTimeline::set_range(std::int64_t start_ns, std::int64_t end_ns) {
    start_ = start_ns;
    end_ = end_ns;
    track_->set_range(start_ns, end_ns);
}

void ReplayTimeline::set_position(std::int64_t ns) {
    track_->set_position(ns);
    time_->setText(seconds_text(track_->position() - start_) + QStringLiteral(" / ") +
                   seconds_text(end_ - start_));
}

void ReplayTimeline::set_alarm_marks(std::vector<std::int64_t> activations) {
    track_->set_marks(std::move(activations));
}

void ReplayTimeline::set_intervals(std::vector<TimelineTrack::Span> intervals) {
    track_->set_intervals(std::move(intervals));
}

void ReplayTimeline::set_playing(bool playing) {
    playing_ = playing;
    play_->setText(playing ? tr("pause") : tr("play"));
}

void ReplayTimeline::set_speed(double speed) {
    const auto& all = speeds();
    const auto it = std::find(all.begin(), all.end(), speed);
    if (it != all.end()) speed_->setCurrentIndex(static_cast<int>(it - all.begin()));
}

bool ReplayTimeline::looping() const {
    return loop_->isChecked();
}

}  // namespace fovea::runtime::app::gui
