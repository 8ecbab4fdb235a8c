#include "runtime/app/gui/alarm_banner.h"

#include <QAction>
#include <QFontMetricsF>
#include <QHBoxLayout>
#include <QPainter>
#include <QPushButton>
#include <functional>
#include <tuple>
#include <vector>

#include "instruments/style.h"
#include "runtime/app/gui/alarm_feed.h"
#include "runtime/app/gui/alarm_style.h"
#include "runtime/app/gui/palette.h"
#include "runtime/duration.h"

namespace fovea::runtime::app::gui {

using alarms::AlarmState;

namespace {

constexpr int kHeight = 40;
constexpr double kAccentWidth = 8;
constexpr double kShapeSize = 22;

QFont banner_font(int pixel_size, bool bold = false) {
    QFont f(QStringLiteral("DejaVu Sans"));
    f.setPixelSize(pixel_size);
    f.setBold(bold);
    return f;
}

// Draws `text` at the left of `room` (vertically centred), elided if it does not fit,
// and moves room's left edge past it. Returns false once the room is used up.
bool draw_segment(QPainter& p, QRectF& room, const QString& text, const QFont& font,
                  const QColor& colour, double gap = 12) {
    if (room.width() < 12 || text.isEmpty()) return room.width() >= 12;
    const QFontMetricsF m(font);
    const QString shown = m.elidedText(text, Qt::ElideRight, room.width());
    p.setFont(font);
    p.setPen(colour);
    p.drawText(room, Qt::AlignLeft | Qt::AlignVCenter, shown);
    room.setLeft(room.left() + m.horizontalAdvance(shown) + gap);
    return shown == text;
}

QString rate_text(const alarms::KpiView& k, const alarms::AlarmSettings& settings) {
    return QStringLiteral("%1 alarms / %2")
        .arg(k.in_window)
        .arg(QString::fromStdString(runtime::format_duration(settings.kpi_window_ns)));
}

}  // namespace

BannerContent banner_content(const alarms::AlarmSnapshot& snapshot,
                             const std::vector<alarms::Rule>& rules) {
    BannerContent c;
    // Sort key of a candidate: unacknowledged before acknowledged, then priority, then
    // active before returned-to-normal, then the oldest activation, then project order.
    using Key = std::tuple<int, int, int, std::int64_t, std::uint32_t>;
    std::optional<Key> best;
    for (std::uint32_t r = 0; r < snapshot.alarms.size() && r < rules.size(); ++r) {
        const auto& v = snapshot.alarms[r];
        if (hidden_state(v.state)) {
            ++c.hidden;
            continue;
        }
        if (v.state == AlarmState::Normal) continue;
        const int rank = priority_rank(rules[r].priority);
        auto& count = c.counts[static_cast<std::size_t>(rank)];
        ++count.shown;
        const bool unack = needs_acknowledgement(v.state);
        if (unack) ++count.unacknowledged;
        const Key key{unack ? 0 : 1, rank, v.state == AlarmState::ReturnedUnacknowledged ? 1 : 0,
                      v.activated_ns, r};
        if (!best || key < *best) {
            best = key;
            c.alarm = r;
            c.unacknowledged = unack;
        }
    }
    return c;
}

AlarmBanner::AlarmBanner(AlarmFeed& feed, QWidget* parent) : QWidget(parent), feed_(feed) {
    setObjectName(QStringLiteral("AlarmBanner"));
    setAttribute(Qt::WA_OpaquePaintEvent);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    ack_ = new QPushButton(tr("Ack"), this);
    ack_->setObjectName(QStringLiteral("AlarmBannerAck"));
    ack_->setToolTip(tr("Acknowledge the alarm shown (Ctrl+Return)"));
    ack_->setFocusPolicy(Qt::NoFocus);  // the keyboard stays with the board
    connect(ack_, &QPushButton::clicked, this, &AlarmBanner::acknowledge_shown);
    auto* ack_key = new QAction(tr("Acknowledge the alarm in the banner"), this);
    ack_key->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Return));
    ack_key->setShortcutContext(Qt::WindowShortcut);
    connect(ack_key, &QAction::triggered, this, &AlarmBanner::acknowledge_shown);
    addAction(ack_key);
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(6, 4, 6, 4);
    layout->addStretch(1);
    layout->addWidget(ack_);
    clock_.start();
    refresh_at(0);
}

QSize AlarmBanner::sizeHint() const {
    return {800, kHeight};
}
QSize AlarmBanner::minimumSizeHint() const {
    return {200, kHeight};
}

void AlarmBanner::refresh() {
    refresh_at(clock_.elapsed());
}

void AlarmBanner::refresh_at(qint64 display_ms) {
    content_ = banner_content(feed_.snapshot(), feed_.rules());
    flash_on_ = (display_ms % kFlashPeriodMs) < kFlashPeriodMs / 2;
    const bool can_ack = flashing() && feed_.pending(*content_.alarm).isEmpty();
    ack_->setEnabled(can_ack);
    const QString text = summary();
    if (text != last_summary_) {
        last_summary_ = text;
        setToolTip(text);
    }
    update();
}

void AlarmBanner::acknowledge_shown() {
    if (!flashing()) return;
    // The alarm the operator saw: content_ is what was painted last.
    feed_.acknowledge(*content_.alarm);
    ack_->setEnabled(false);
}

QString AlarmBanner::summary() const {
    QStringList parts;
    if (content_.alarm) {
        const auto r = *content_.alarm;
        const auto& rule = feed_.rules()[r];
        const auto& v = feed_.snapshot().alarms[r];
        parts << priority_text(rule.priority) << state_text(v.state)
              << QString::fromStdString(rule.name) << QString::fromStdString(rule.message)
              << format_alarm_value(v, alarm_unit(rule, feed_.registry()));
        if (v.activated_ns >= 0)
            parts << format_age(feed_.now_ns() - v.activated_ns) + QStringLiteral(" ago");
        const QString pending = feed_.pending(r);
        if (!pending.isEmpty()) parts << pending;
    } else {
        parts << tr("No alarms");
    }
    static const char* names[] = {"critical", "high", "medium", "low"};
    for (std::size_t i = 0; i < content_.counts.size(); ++i)
        parts << QStringLiteral("%1 %2/%3")
                     .arg(QLatin1String(names[i]))
                     .arg(content_.counts[i].unacknowledged)
                     .arg(content_.counts[i].shown);
    if (content_.hidden) parts << QStringLiteral("%1 hidden").arg(content_.hidden);
    const auto& k = feed_.snapshot().kpis;
    if (k.flood) parts << QStringLiteral("FLOOD");
    parts << rate_text(k, feed_.settings());
    if (k.flood && k.first_out_rule < feed_.rules().size())
        parts << QStringLiteral("first out: ") +
                     QString::fromStdString(feed_.rules()[k.first_out_rule].name);
    return parts.join(QStringLiteral(" | "));
}

void AlarmBanner::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), Colours::panel());
    p.setPen(Colours::background());
    p.drawLine(0, height() - 1, width(), height() - 1);
    QRectF room(0, 0, ack_->geometry().left() - 8.0, height());
    paint_counts(p, room);
    paint_alarm(p, room);
}

void AlarmBanner::paint_alarm(QPainter& p, const QRectF& area) const {
    QRectF room = area;
    if (!content_.alarm) {
        room.setLeft(kAccentWidth + 10);
        draw_segment(p, room, tr("No alarms"), banner_font(14), Colours::dim_text());
        return;
    }
    const auto r = *content_.alarm;
    const auto& rule = feed_.rules()[r];
    const auto& v = feed_.snapshot().alarms[r];
    const QColor colour = priority_colour(rule.priority);
    const bool solid = flash_on();
    // The flashing cue: the accent bar and the shape are solid in the on phase and
    // empty in the off phase; an acknowledged alarm stays solid.
    if (solid) p.fillRect(QRectF(0, 0, kAccentWidth, height() - 1), colour);
    instruments::style::paint_alarm_symbol(
        p, QPointF(kAccentWidth + 6 + kShapeSize / 2, height() / 2.0), kShapeSize, rule.priority,
        solid);
    room.setLeft(kAccentWidth + 12 + kShapeSize + 10);
    draw_segment(p, room, state_text(v.state), banner_font(13, true), colour) &&
        draw_segment(p, room, QString::fromStdString(rule.name), banner_font(14, true),
                     Colours::text()) &&
        draw_segment(p, room, QString::fromStdString(rule.message), banner_font(14),
                     Colours::text()) &&
        draw_segment(p, room, format_alarm_value(v, alarm_unit(rule, feed_.registry())),
                     banner_font(14, true), v.questionable ? Colours::questionable() : colour) &&
        draw_segment(
            p, room,
            v.activated_ns >= 0 ? format_age(feed_.now_ns() - v.activated_ns) + tr(" ago") : "",
            banner_font(13), Colours::dim_text()) &&
        draw_segment(p, room, feed_.pending(r), banner_font(13), Colours::dim_text());
}

// What the alarm's segments need at least: the cue, its state and its name.
double AlarmBanner::alarm_min_width() const {
    if (!content_.alarm)
        return kAccentWidth + 10 +
               QFontMetricsF(banner_font(14)).horizontalAdvance(tr("No alarms"));
    const auto r = *content_.alarm;
    return kAccentWidth + 12 + kShapeSize + 10 +
           QFontMetricsF(banner_font(13, true))
               .horizontalAdvance(state_text(feed_.snapshot().alarms[r].state)) +
           QFontMetricsF(banner_font(14, true))
               .horizontalAdvance(QString::fromStdString(feed_.rules()[r].name)) +
           24;
}

void AlarmBanner::paint_counts(QPainter& p, QRectF& room) const {
    // Right to left: rate or flood, hidden, then the four priorities. When the banner is
    // narrow the alarm's state and name keep their room and the least important pieces
    // go first: the rate, the hidden count, then the counts from low to critical.
    const QFont font = banner_font(12), bold = banner_font(12, true);
    const QFontMetricsF m(font), mb(bold);
    const double cy = height() / 2.0;
    struct Piece {
        double width;  // with the gap on its left
        int importance;
        std::function<void(double right)> draw;
    };
    std::vector<Piece> pieces;
    const auto& k = feed_.snapshot().kpis;
    QString rate = rate_text(k, feed_.settings());
    if (k.flood && k.first_out_rule < feed_.rules().size())
        rate += QStringLiteral(", first out ") +
                QString::fromStdString(feed_.rules()[k.first_out_rule].name);
    const double rate_w = m.horizontalAdvance(rate);
    pieces.push_back({rate_w + 6 + (k.flood ? 0 : 10), 0, [&, rate, rate_w](double right) {
                          p.setFont(font);
                          p.setPen(k.flood ? Colours::text() : Colours::dim_text());
                          p.drawText(QRectF(right - rate_w, 0, rate_w, height()),
                                     Qt::AlignVCenter | Qt::AlignRight, rate);
                      }});
    if (k.flood) {  // a filled box with the word, so a flood never depends on colour
        const QString word = tr("FLOOD");
        const double w = mb.horizontalAdvance(word) + 12;
        pieces.push_back({w + 16, 6, [&, word, w](double right) {
                              const QRectF box(right - w, cy - 10, w, 20);
                              p.fillRect(box, Colours::critical());
                              p.setFont(bold);
                              p.setPen(QColor(0x10, 0x10, 0x10));
                              p.drawText(box, Qt::AlignCenter, word);
                          }});
    }
    if (content_.hidden) {
        const QString hidden = tr("%1 hidden").arg(content_.hidden);
        const double w = m.horizontalAdvance(hidden);
        pieces.push_back({w + 14, 1, [&, hidden, w](double right) {
                              p.setFont(font);
                              p.setPen(Colours::dim_text());
                              p.drawText(QRectF(right - w, 0, w, height()),
                                         Qt::AlignVCenter | Qt::AlignRight, hidden);
                          }});
    }
    static constexpr models::AlarmPriority kOrder[] = {
        models::AlarmPriority::Low, models::AlarmPriority::Medium, models::AlarmPriority::High,
        models::AlarmPriority::Critical};
    int importance = 2;
    for (auto priority : kOrder) {
        const auto& count = content_.counts[static_cast<std::size_t>(priority_rank(priority))];
        const QString text = QStringLiteral("%1/%2").arg(count.unacknowledged).arg(count.shown);
        const double w = mb.horizontalAdvance(text);
        pieces.push_back(
            {w + 4 + 16 + 12, importance++, [&, count, text, w, priority](double right) {
                 p.setFont(count.shown ? bold : font);
                 p.setPen(count.shown ? Colours::text() : Colours::dim_text());
                 p.drawText(QRectF(right - w, 0, w, height()), Qt::AlignVCenter | Qt::AlignRight,
                            text);
                 // None of this priority: the shape in the background.
                 p.setOpacity(count.shown ? 1.0 : 0.35);
                 instruments::style::paint_alarm_symbol(p, QPointF(right - w - 4 - 8, cy), 16,
                                                        priority,
                                                        count.unacknowledged == 0 || flash_on());
                 p.setOpacity(1.0);
             }});
    }
    const double budget = room.width() - alarm_min_width() - 14;
    std::vector<char> kept(pieces.size(), 1);
    double total = 0;
    for (const auto& piece : pieces) total += piece.width;
    for (int least = 0; total > budget && least <= 6; ++least)
        for (std::size_t i = 0; i < pieces.size(); ++i)
            if (kept[i] && pieces[i].importance == least) kept[i] = 0, total -= pieces[i].width;
    double right = room.right() - 4;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        if (!kept[i]) continue;
        pieces[i].draw(right);
        right -= pieces[i].width;
    }
    room.setRight(std::max(room.left(), right - 8));
}

}  // namespace fovea::runtime::app::gui
