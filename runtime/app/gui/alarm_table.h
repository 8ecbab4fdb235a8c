#pragma once
// The alarm list's table: one row per [[alarm]] rule over AlarmFeed's snapshot
// (priority, state, alarm, message, value, quality, since, shelved until, note), and
// the filter in front of it (text, priorities, state group) that also sorts by each
// column's own order (priority by rank, times by time, not by their text).
// Every colour cue has a text twin: the priority's shape and number, the state word,
// "? " before a questionable value, "FIRST OUT" and "chattering" in words.
// Thread contract: GUI thread only.

#include <QAbstractTableModel>
#include <QSortFilterProxyModel>
#include <array>
#include <cstdint>

namespace fovea::runtime::app::gui {

class AlarmFeed;

class AlarmTableModel final : public QAbstractTableModel {
    Q_OBJECT
  public:
    enum Column {
        Priority,
        State,
        Alarm,
        Message,
        Value,
        Quality,
        Since,
        ShelvedUntil,
        Note,
        kColumns
    };
    static constexpr int kSortRole = Qt::UserRole + 1;  // what the column sorts by
    static constexpr int kRuleRole = Qt::UserRole + 2;  // the row's rule index (uint)

    explicit AlarmTableModel(const AlarmFeed& feed, QObject* parent = nullptr);

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role) const override;

    // The display tick, after AlarmFeed::update(): everything when the snapshot or a
    // pending command changed, else only the columns that show ages.
    void refresh();

  private:
    QVariant display(std::uint32_t rule, int column) const;
    QVariant sort_key(std::uint32_t rule, int column) const;

    const AlarmFeed& feed_;
    qint64 last_age_second_ = -1;
};

class AlarmFilter final : public QSortFilterProxyModel {
    Q_OBJECT
  public:
    // Which alarms are listed. Shelved, suppressed and out-of-service alarms are apart
    // from the ones that need the operator (ISA-18.2 keeps them visible on request).
    enum class StateGroup {
        NeedsAttention,  // shown and not normal: unack, ack, returned-unack
        Unacknowledged,  // unack and returned-unack
        Acknowledged,
        Hidden,  // shelved, suppressed by design, out of service
        Shelved,
        Suppressed,
        OutOfService,
        All,  // every rule, normal ones too
    };
    static constexpr int kStateGroups = 8;
    static QString group_name(StateGroup g);

    explicit AlarmFilter(const AlarmFeed& feed, QObject* parent = nullptr);

    void set_text(const QString& text);  // in the name, message, note or signal names
    void set_priority_shown(int rank, bool shown);
    bool priority_shown(int rank) const { return priorities_[static_cast<std::size_t>(rank)]; }
    void set_state_group(StateGroup group);
    StateGroup state_group() const { return group_; }
    // The row's rule index.
    std::uint32_t rule_at(int proxy_row) const;

  protected:
    bool filterAcceptsRow(int source_row, const QModelIndex& source_parent) const override;
    bool lessThan(const QModelIndex& left, const QModelIndex& right) const override;

  private:
    const AlarmFeed& feed_;
    QString text_;
    std::array<bool, 4> priorities_{true, true, true, true};
    StateGroup group_ = StateGroup::NeedsAttention;
};

}  // namespace fovea::runtime::app::gui
