#include "runtime/app/gui/alarm_table.h"

#include <QFont>
#include <limits>
#include <tuple>

#include "runtime/app/gui/alarm_feed.h"
#include "runtime/app/gui/alarm_style.h"
#include "runtime/app/gui/palette.h"

namespace fovea::runtime::app::gui {

using alarms::AlarmState;

namespace {

// The state column's order: what needs the operator first.
int state_order(AlarmState s) {
    switch (s) {
        case AlarmState::Unacknowledged:
            return 0;
        case AlarmState::ReturnedUnacknowledged:
            return 1;
        case AlarmState::Acknowledged:
            return 2;
        case AlarmState::Shelved:
            return 3;
        case AlarmState::SuppressedByDesign:
            return 4;
        case AlarmState::OutOfService:
            return 5;
        case AlarmState::Normal:
            return 6;
    }
    return 7;
}

bool in_attention(AlarmState s) {
    return s != AlarmState::Normal && !hidden_state(s);
}

}  // namespace

// ---- model ----------------------------------------------------------------------

AlarmTableModel::AlarmTableModel(const AlarmFeed& feed, QObject* parent)
    : QAbstractTableModel(parent), feed_(feed) {}

int AlarmTableModel::rowCount(const QModelIndex& parent) const {
    return parent.isValid() ? 0 : static_cast<int>(feed_.rules().size());
}

int AlarmTableModel::columnCount(const QModelIndex& parent) const {
    return parent.isValid() ? 0 : kColumns;
}

QVariant AlarmTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole || section < 0 ||
        section >= kColumns)
        return {};
    static const char* names[] = {"Priority", "State", "Alarm",         "Message", "Value",
                                  "Quality",  "Since", "Shelved until", "Note"};
    return QString::fromLatin1(names[section]);
}

QVariant AlarmTableModel::data(const QModelIndex& index, int role) const {
    if (!index.isValid() || index.row() >= rowCount()) return {};
    const auto r = static_cast<std::uint32_t>(index.row());
    const auto& rule = feed_.rules()[r];
    const auto& v = feed_.snapshot().alarms[r];
    const int column = index.column();
    switch (role) {
        case Qt::DisplayRole:
            return display(r, column);
        case kSortRole:
            return sort_key(r, column);
        case kRuleRole:
            return r;
        case Qt::DecorationRole:
            if (column == Priority) return priority_pixmap(rule.priority, in_attention(v.state));
            return {};
        case Qt::ForegroundRole:
            if (column == Value && v.questionable) return Colours::questionable();
            if (!in_attention(v.state)) return Colours::dim_text();
            if (column == Priority || column == State) return priority_colour(rule.priority);
            return {};
        case Qt::FontRole:
            if (needs_acknowledgement(v.state)) {
                QFont bold;
                bold.setBold(true);
                return bold;
            }
            return {};
        case Qt::TextAlignmentRole:
            if (column == Value) return QVariant(Qt::AlignRight | Qt::AlignVCenter);
            return {};
        case Qt::ToolTipRole: {
            QString signal_names;
            for (const auto& name : rule.signals)
                signal_names += (signal_names.isEmpty() ? "" : ", ") + QString::fromStdString(name);
            return QStringLiteral("%1 (%2, limit %3) on %4; activations %5")
                .arg(QString::fromStdString(rule.name),
                     QString::fromUtf8(alarms::to_string(rule.kind).data()))
                .arg(rule.limit)
                .arg(signal_names)
                .arg(v.activations);
        }
        default:
            return {};
    }
}

QVariant AlarmTableModel::display(std::uint32_t r, int column) const {
    const auto& rule = feed_.rules()[r];
    const auto& v = feed_.snapshot().alarms[r];
    const std::int64_t now = feed_.now_ns();
    switch (column) {
        case Priority:
            return priority_text(rule.priority);
        case State: {
            const QString pending = feed_.pending(r);
            return pending.isEmpty() ? state_cue(v)
                                     : state_cue(v) + QStringLiteral(" (") + pending + ')';
        }
        case Alarm: {
            QString name = QString::fromStdString(rule.name);
            if (v.first_out) name += QStringLiteral("  FIRST OUT");
            return name;
        }
        case Message:
            return QString::fromStdString(rule.message);
        case Value:
            return format_alarm_value(v, alarm_unit(rule, feed_.registry()));
        case Quality:
            return format_alarm_quality(v);
        case Since:
            if (v.state == AlarmState::Normal && v.activations == 0) return QStringLiteral("-");
            return QStringLiteral("%1 (%2 ago)")
                .arg(format_data_time(v.since_ns), format_age(now - v.since_ns));
        case ShelvedUntil:
            if (v.shelve == alarms::ShelveKind::OneShot) return tr("until it returns to normal");
            if (v.shelve == alarms::ShelveKind::Timed)
                return QStringLiteral("%1 (in %2)")
                    .arg(format_data_time(v.shelved_until_ns),
                         format_age(v.shelved_until_ns - now));
            return QString();
        case Note:
            return QString::fromStdString(v.operator_note);
        default:
            return {};
    }
}

QVariant AlarmTableModel::sort_key(std::uint32_t r, int column) const {
    const auto& rule = feed_.rules()[r];
    const auto& v = feed_.snapshot().alarms[r];
    switch (column) {
        case Priority:
            return priority_rank(rule.priority);
        case State:
            return state_order(v.state);
        case Alarm:
            return QString::fromStdString(rule.name).toLower();
        case Message:
            return QString::fromStdString(rule.message).toLower();
        case Value:
            return v.value;
        case Quality:
            return (v.questionable ? 0 : 10) - static_cast<int>(v.quality.severity);
        case Since:
            return static_cast<qlonglong>(v.since_ns);
        case ShelvedUntil:
            if (v.shelve == alarms::ShelveKind::OneShot)
                return std::numeric_limits<qlonglong>::max();
            return static_cast<qlonglong>(v.shelve == alarms::ShelveKind::Timed ? v.shelved_until_ns
                                                                                : -1);
        case Note:
            return QString::fromStdString(v.operator_note).toLower();
        default:
            return {};
    }
}

void AlarmTableModel::refresh() {
    if (rowCount() == 0) return;
    const qint64 tenth = feed_.now_ns() / 100'000'000;  // ages are shown to 0.1 s
    if (feed_.changed()) {
        Q_EMIT dataChanged(index(0, 0), index(rowCount() - 1, kColumns - 1));
    } else if (tenth != last_age_second_) {
        Q_EMIT dataChanged(index(0, Since), index(rowCount() - 1, ShelvedUntil), {Qt::DisplayRole});
    }
    last_age_second_ = tenth;
}

// ---- filter ---------------------------------------------------------------------

QString AlarmFilter::group_name(StateGroup g) {
    switch (g) {
        case StateGroup::NeedsAttention:
            return tr("Needing attention");
        case StateGroup::Unacknowledged:
            return tr("Unacknowledged");
        case StateGroup::Acknowledged:
            return tr("Acknowledged");
        case StateGroup::Hidden:
            return tr("Shelved, suppressed, out of service");
        case StateGroup::Shelved:
            return tr("Shelved");
        case StateGroup::Suppressed:
            return tr("Suppressed by design");
        case StateGroup::OutOfService:
            return tr("Out of service");
        case StateGroup::All:
            return tr("All alarms");
    }
    return {};
}

AlarmFilter::AlarmFilter(const AlarmFeed& feed, QObject* parent)
    : QSortFilterProxyModel(parent), feed_(feed) {
    setSortRole(AlarmTableModel::kSortRole);
    setDynamicSortFilter(true);
}

void AlarmFilter::set_text(const QString& text) {
    text_ = text.trimmed();
    invalidateFilter();
}

void AlarmFilter::set_priority_shown(int rank, bool shown) {
    priorities_.at(static_cast<std::size_t>(rank)) = shown;
    invalidateFilter();
}

void AlarmFilter::set_state_group(StateGroup group) {
    group_ = group;
    invalidateFilter();
}

std::uint32_t AlarmFilter::rule_at(int proxy_row) const {
    return data(index(proxy_row, 0), AlarmTableModel::kRuleRole).toUInt();
}

bool AlarmFilter::filterAcceptsRow(int source_row, const QModelIndex&) const {
    const auto r = static_cast<std::uint32_t>(source_row);
    if (r >= feed_.rules().size() || r >= feed_.snapshot().alarms.size()) return false;
    const auto& rule = feed_.rules()[r];
    const auto& v = feed_.snapshot().alarms[r];
    if (!priorities_[static_cast<std::size_t>(priority_rank(rule.priority))]) return false;
    bool in_group = true;
    switch (group_) {
        case StateGroup::NeedsAttention:
            in_group = in_attention(v.state);
            break;
        case StateGroup::Unacknowledged:
            in_group = needs_acknowledgement(v.state);
            break;
        case StateGroup::Acknowledged:
            in_group = v.state == AlarmState::Acknowledged;
            break;
        case StateGroup::Hidden:
            in_group = hidden_state(v.state);
            break;
        case StateGroup::Shelved:
            in_group = v.shelve != alarms::ShelveKind::None;
            break;
        case StateGroup::Suppressed:
            in_group = v.suppressed;
            break;
        case StateGroup::OutOfService:
            in_group = v.out_of_service;
            break;
        case StateGroup::All:
            break;
    }
    if (!in_group) return false;
    if (text_.isEmpty()) return true;
    auto has = [&](const std::string& s) {
        return QString::fromStdString(s).contains(text_, Qt::CaseInsensitive);
    };
    if (has(rule.name) || has(rule.message) || has(v.operator_note)) return true;
    for (const auto& name : rule.signals)
        if (has(name)) return true;
    return false;
}

bool AlarmFilter::lessThan(const QModelIndex& left, const QModelIndex& right) const {
    const QVariant a = left.data(AlarmTableModel::kSortRole),
                   b = right.data(AlarmTableModel::kSortRole);
    if (a.typeId() == QMetaType::QString) {
        const int c = QString::compare(a.toString(), b.toString());
        if (c != 0) return c < 0;
    } else if (a.typeId() == QMetaType::LongLong) {
        if (a.toLongLong() != b.toLongLong()) return a.toLongLong() < b.toLongLong();
    } else if (a.toDouble() != b.toDouble()) {
        return a.toDouble() < b.toDouble();
    }
    // Equal in the sorted column: priority, then the oldest change, then project order,
    // so the order never depends on how the rows happened to arrive.
    const auto key = [&](const QModelIndex& i) {
        const auto r = i.data(AlarmTableModel::kRuleRole).toUInt();
        const auto& v = feed_.snapshot().alarms[r];
        return std::make_tuple(priority_rank(feed_.rules()[r].priority), v.since_ns, r);
    };
    return key(left) < key(right);
}

}  // namespace fovea::runtime::app::gui
