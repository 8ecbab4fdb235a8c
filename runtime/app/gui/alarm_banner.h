#pragma once
// The alarm banner: a strip above the board with the most important alarm that needs
// the operator (unacknowledged first: priority, then active before returned-to-normal,
// then oldest; when every alarm is acknowledged, the most important standing one,
// steady), its message, value and age; per priority the unacknowledged and shown
// counts; how many alarms are hidden (shelved, suppressed, out of service); and the
// EEMUA 191 alarm rate, which turns into a flood indicator with the first-out alarm.
// An unacknowledged alarm flashes (1 Hz, its priority shape solid / outlined) until it
// is acknowledged; colours come with their shape, number and state word.
// "Ack" (or Ctrl+Return in the window) acknowledges the alarm shown.
// Thread contract: GUI thread only; reads AlarmFeed's snapshot.

#include <QElapsedTimer>
#include <QWidget>
#include <array>
#include <cstdint>
#include <optional>

#include "runtime/alarms/rule.h"
#include "runtime/alarms/snapshot.h"

class QPushButton;

namespace fovea::runtime::app::gui {

class AlarmFeed;

struct PriorityCount {
    std::uint32_t unacknowledged = 0;  // unack and returned-unack
    std::uint32_t shown = 0;           // every alarm in view that is not normal
};

// What the banner shows, from one snapshot. Pure.
struct BannerContent {
    std::optional<std::uint32_t> alarm;   // the rule shown
    bool unacknowledged = false;          // the alarm shown needs acknowledgement (flashes)
    std::array<PriorityCount, 4> counts;  // by priority rank: critical, high, medium, low
    std::uint32_t hidden = 0;             // shelved, suppressed by design, out of service
};
BannerContent banner_content(const alarms::AlarmSnapshot& snapshot,
                             const std::vector<alarms::Rule>& rules);

class AlarmBanner final : public QWidget {
    Q_OBJECT
  public:
    static constexpr int kFlashPeriodMs = 1000;  // ISA-101: slow flashing, about 1 Hz

    explicit AlarmBanner(AlarmFeed& feed, QWidget* parent = nullptr);

    // The display tick (after AlarmFeed::update()); the flash phase runs on the
    // banner's own presentation clock.
    void refresh();
    // The same at a given presentation time in ms (tests pick the flash phase).
    void refresh_at(qint64 display_ms);

    const BannerContent& content() const { return content_; }
    bool flashing() const { return content_.alarm && content_.unacknowledged; }
    // The cue's phase: true while the shape is solid (always, when not flashing).
    bool flash_on() const { return !flashing() || flash_on_; }
    QPushButton* ack_button() const { return ack_; }
    // The banner's line as text (the same words it paints; tooltips and tests).
    QString summary() const;
    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

  protected:
    void paintEvent(QPaintEvent* event) override;

  private:
    void acknowledge_shown();
    void paint_counts(QPainter& p, QRectF& room) const;
    double alarm_min_width() const;
    void paint_alarm(QPainter& p, const QRectF& room) const;

    AlarmFeed& feed_;
    QPushButton* ack_ = nullptr;
    QElapsedTimer clock_;  // presentation time for the flashing only, never data time
    BannerContent content_;
    bool flash_on_ = true;
    QString last_summary_;
};

}  // namespace fovea::runtime::app::gui
