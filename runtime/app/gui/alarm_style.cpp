#include "runtime/app/gui/alarm_style.h"

#include <QDateTime>
#include <QFont>
#include <QPainter>
#include <QPainterPath>
#include <array>
#include <cmath>

#include "instruments/style.h"
#include "runtime/app/gui/palette.h"

namespace fovea::runtime::app::gui {

using alarms::AlarmState;
using models::AlarmPriority;

QColor priority_colour(AlarmPriority p) {
    return instruments::style::alarm_color(p);
}

int priority_rank(AlarmPriority p) {
    return models::priority_number(p) - 1;  // critical 0 ... low 3
}

QString priority_text(AlarmPriority p) {
    switch (p) {
        case AlarmPriority::Critical:
            return QStringLiteral("1 Critical");
        case AlarmPriority::High:
            return QStringLiteral("2 High");
        case AlarmPriority::Medium:
            return QStringLiteral("3 Medium");
        case AlarmPriority::Low:
            return QStringLiteral("4 Low");
        case AlarmPriority::None:
            break;
    }
    return {};
}

QPixmap priority_pixmap(AlarmPriority p, bool solid, int size) {
    // A handful of pixmaps, drawn once: 4 priorities x 2 fills for the sizes in use.
    struct Entry {
        int size = 0;
        QPixmap pixmap;
    };
    static std::array<Entry, 8> cache;
    Entry& e = cache[static_cast<std::size_t>(priority_rank(p) * 2 + (solid ? 1 : 0))];
    if (e.size != size) {
        e.pixmap = QPixmap(size, size);
        e.pixmap.fill(Qt::transparent);
        QPainter painter(&e.pixmap);
        instruments::style::paint_alarm_symbol(painter, QPointF(size / 2.0, size / 2.0), size - 1.0,
                                               p, solid);
        e.size = size;
    }
    return e.pixmap;
}

QString state_text(AlarmState s) {
    switch (s) {
        case AlarmState::Normal:
            return QStringLiteral("NORMAL");
        case AlarmState::Unacknowledged:
            return QStringLiteral("UNACK");
        case AlarmState::Acknowledged:
            return QStringLiteral("ACK");
        case AlarmState::ReturnedUnacknowledged:
            return QStringLiteral("RTN UNACK");
        case AlarmState::Shelved:
            return QStringLiteral("SHELVED");
        case AlarmState::SuppressedByDesign:
            return QStringLiteral("SUPPRESSED");
        case AlarmState::OutOfService:
            return QStringLiteral("OUT OF SERVICE");
    }
    return {};
}

QString state_cue(const alarms::AlarmView& v) {
    QString text = state_text(v.state);
    if (hidden_state(v.state) && v.active) text += QStringLiteral(", active");
    if (v.chattering) text += QStringLiteral(", chattering");
    return text;
}

bool needs_acknowledgement(AlarmState s) {
    return s == AlarmState::Unacknowledged || s == AlarmState::ReturnedUnacknowledged;
}

bool hidden_state(AlarmState s) {
    return s == AlarmState::Shelved || s == AlarmState::SuppressedByDesign ||
           s == AlarmState::OutOfService;
}

QString format_data_time(std::int64_t t_ns) {
    // Live data is stamped with Unix time; anything before 2001 is a run that starts at 0.
    constexpr std::int64_t kLiveAfterNs = 1'000'000'000'000'000'000;
    if (t_ns >= kLiveAfterNs)
        return QDateTime::fromMSecsSinceEpoch(t_ns / 1'000'000)
            .toString(QStringLiteral("HH:mm:ss"));
    return QStringLiteral("%1 s").arg(static_cast<double>(t_ns) * 1e-9, 0, 'f', 1);
}

QString format_age(std::int64_t ns) {
    const double s = static_cast<double>(std::max<std::int64_t>(ns, 0)) * 1e-9;
    if (s < 60) return QStringLiteral("%1 s").arg(s, 0, 'f', 1);
    const auto whole = static_cast<std::int64_t>(s);
    if (whole < 3600) return QStringLiteral("%1 min %2 s").arg(whole / 60).arg(whole % 60);
    return QStringLiteral("%1 h %2 min").arg(whole / 3600).arg(whole % 3600 / 60);
}

QString alarm_unit(const alarms::Rule& rule, const models::SignalRegistry& registry) {
    if (rule.signal_ids.empty() || rule.signal_ids.front() >= registry.size()) return {};
    if (rule.kind == alarms::AlarmKind::State) return {};
    const QString unit = QString::fromStdString(registry.info(rule.signal_ids.front()).unit);
    if (rule.kind == alarms::AlarmKind::RateOfChange)
        return unit.isEmpty() ? QStringLiteral("/s") : unit + "/s";
    return unit;
}

QString format_alarm_value(const alarms::AlarmView& v, const QString& unit) {
    if (v.signal == models::kInvalidSignal) return QStringLiteral("-");  // not evaluated yet
    QString text =
        std::isfinite(v.value) ? QString::number(v.value, 'g', 5) : QStringLiteral("not a number");
    if (!unit.isEmpty()) text += ' ' + unit;
    return v.questionable ? QStringLiteral("? ") + text : text;
}

QString format_alarm_quality(const alarms::AlarmView& v) {
    const QString q = QString::fromStdString(models::format_quality(v.quality));
    if (!v.questionable) return v.quality.is_good() ? q : QStringLiteral("? ") + q;
    // Questionable with a Good quality: the input is overdue but not flagged stale yet.
    QString why = QStringLiteral("input overdue");
    if (v.quality.severity == models::Severity::Uncertain)
        why = QString::fromUtf8(models::to_string(v.quality.reason).data());
    if (v.quality.is_bad()) why = q;
    return QStringLiteral("? questionable: ") + why;
}

}  // namespace fovea::runtime::app::gui
