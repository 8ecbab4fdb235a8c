#pragma once
// The signal browser: every signal with its current value and quality, a search
// field, and a pin column (pinned signals get a high degree of interest).
// Thread contract: GUI thread only. refresh() reads the process model lock-free.

#include <QAbstractTableModel>
#include <QSortFilterProxyModel>
#include <QWidget>
#include <set>
#include <vector>

#include "models/process_model.h"

class QLineEdit;
class QTableView;

namespace fovea::runtime::app::gui {

class SignalTableModel final : public QAbstractTableModel {
    Q_OBJECT
  public:
    enum Column { Pin, Name, Value, Unit, Quality, Source, kColumns };

    explicit SignalTableModel(const models::ProcessModel& model, QObject* parent = nullptr);

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role) const override;
    Qt::ItemFlags flags(const QModelIndex& index) const override;
    bool setData(const QModelIndex& index, const QVariant& value, int role) override;
    // Rows dragged out (onto the board in edit mode): their signals' names, once each.
    QStringList mimeTypes() const override;
    QMimeData* mimeData(const QModelIndexList& indexes) const override;

    // Re-reads values and qualities (call at the display tick).
    void refresh();
    // Reads `model` from now on: a session of the same project (a replay's seek back).
    void set_model(const models::ProcessModel& model);
    const std::set<models::SignalId>& pins() const { return pins_; }
    void set_pinned(models::SignalId id, bool pinned);

  Q_SIGNALS:
    void pins_changed();

  private:
    const models::ProcessModel* model_;
    std::set<models::SignalId> pins_;
};

class SignalBrowser final : public QWidget {
    Q_OBJECT
  public:
    explicit SignalBrowser(const models::ProcessModel& model, QWidget* parent = nullptr);
    SignalTableModel& table() { return table_; }
    void refresh() { table_.refresh(); }
    void set_model(const models::ProcessModel& model) { table_.set_model(model); }
    QLineEdit* search_field() const { return search_; }
    QTableView* view() const { return view_; }

  private:
    SignalTableModel table_;
    QSortFilterProxyModel filter_;
    QLineEdit* search_ = nullptr;
    QTableView* view_ = nullptr;
};

// "1.234", "0x1F" ...: a value as the browser shows it (shortest exact form, at most
// 6 significant digits for reading, the unit apart).
QString format_value(double value);
// "good", "? stale", "x bad: no_communication": a symbol first, so quality never
// depends on colour alone.
QString format_quality_cue(models::Quality q);

}  // namespace fovea::runtime::app::gui
