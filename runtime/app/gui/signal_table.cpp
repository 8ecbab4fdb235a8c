#include "runtime/app/gui/signal_table.h"

#include <cassert>

#include <QHeaderView>
#include <QLineEdit>
#include <QTableView>
#include <QVBoxLayout>
#include <set>

#include "runtime/app/board/signal_drag.h"
#include "runtime/app/gui/palette.h"

namespace fovea::runtime::app::gui {

QString format_value(double value) {
    return QString::number(value, 'g', 6);
}

QString format_quality_cue(models::Quality q) {
    const QString reason = QString::fromUtf8(models::to_string(q.reason).data());
    switch (q.severity) {
        case models::Severity::Good:
            return QStringLiteral("good");
        case models::Severity::Uncertain:
            return QStringLiteral("? ") + reason;
        case models::Severity::Bad:
            return QStringLiteral("x bad: ") + reason;
    }
    return {};
}

SignalTableModel::SignalTableModel(const models::ProcessModel& model, QObject* parent)
    : QAbstractTableModel(parent), model_(&model) {}

void SignalTableModel::set_model(const models::ProcessModel& model) {
    // Another session of the same project: the same signals in the same rows, so the
    // view keeps its selection, sorting and scroll position.
    assert(model.size() == model_->size());
    model_ = &model;
    refresh();
}

int SignalTableModel::rowCount(const QModelIndex& parent) const {
    return parent.isValid() ? 0 : static_cast<int>(model_->size());
}

int SignalTableModel::columnCount(const QModelIndex& parent) const {
    return parent.isValid() ? 0 : kColumns;
}

QVariant SignalTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
    static const char* names[] = {"Pin", "Signal", "Value", "Unit", "Quality", "Source"};
    return QString::fromLatin1(names[section]);
}

Qt::ItemFlags SignalTableModel::flags(const QModelIndex& index) const {
    auto f = QAbstractTableModel::flags(index);
    if (index.column() == Pin) f |= Qt::ItemIsUserCheckable;
    if (index.isValid()) f |= Qt::ItemIsDragEnabled;
    return f;
}

QStringList SignalTableModel::mimeTypes() const {
    return {QString::fromLatin1(board::kSignalsMimeType)};
}

QMimeData* SignalTableModel::mimeData(const QModelIndexList& indexes) const {
    // One name per row, in the rows' order, whichever cells of it are selected.
    std::set<int> rows;
    for (const auto& index : indexes)
        if (index.isValid()) rows.insert(index.row());
    QStringList names;
    for (int row : rows) names << data(index(row, Name), Qt::DisplayRole).toString();
    return board::signals_mime_data(names);
}

QVariant SignalTableModel::data(const QModelIndex& index, int role) const {
    if (!index.isValid()) return {};
    const auto id = static_cast<models::SignalId>(index.row());
    const auto& info = model_->registry().info(id);
    if (index.column() == Pin && role == Qt::CheckStateRole)
        return pins_.contains(id) ? Qt::Checked : Qt::Unchecked;
    if (role == Qt::ToolTipRole) return QString::fromStdString(info.description);
    const auto latest = model_->latest(id);
    const auto quality = model_->current_quality(id);
    if (role == Qt::ForegroundRole && index.column() == Quality && !quality.is_good())
        return Colours::questionable();
    if (role == Qt::TextAlignmentRole && index.column() == Value)
        return QVariant(Qt::AlignRight | Qt::AlignVCenter);
    if (role != Qt::DisplayRole) return {};
    switch (index.column()) {
        case Name:
            return QString::fromStdString(info.name);
        case Value:
            return latest ? format_value(latest->value) : QStringLiteral("-");
        case Unit:
            return QString::fromStdString(info.unit);
        case Quality:
            return latest ? format_quality_cue(quality) : QStringLiteral("? never received");
        case Source:
            return QString::fromStdString(info.source);
        default:
            return {};
    }
}

bool SignalTableModel::setData(const QModelIndex& index, const QVariant& value, int role) {
    if (index.column() != Pin || role != Qt::CheckStateRole) return false;
    set_pinned(static_cast<models::SignalId>(index.row()), value.toInt() == Qt::Checked);
    return true;
}

void SignalTableModel::set_pinned(models::SignalId id, bool pinned) {
    const bool changed = pinned ? pins_.insert(id).second : pins_.erase(id) > 0;
    if (!changed) return;
    const QModelIndex cell = index(static_cast<int>(id), Pin);
    Q_EMIT dataChanged(cell, cell, {Qt::CheckStateRole});
    Q_EMIT pins_changed();
}

void SignalTableModel::refresh() {
    if (model_->size() == 0) return;
    Q_EMIT dataChanged(index(0, Value), index(rowCount() - 1, Quality),
                       {Qt::DisplayRole, Qt::ForegroundRole});
}

SignalBrowser::SignalBrowser(const models::ProcessModel& model, QWidget* parent)
    : QWidget(parent), table_(model) {
    filter_.setSourceModel(&table_);
    filter_.setFilterCaseSensitivity(Qt::CaseInsensitive);
    filter_.setFilterKeyColumn(SignalTableModel::Name);
    search_ = new QLineEdit(this);
    search_->setPlaceholderText(tr("Search signals (Ctrl+F)"));
    search_->setClearButtonEnabled(true);
    connect(search_, &QLineEdit::textChanged, &filter_,
            &QSortFilterProxyModel::setFilterFixedString);
    view_ = new QTableView(this);
    view_->setModel(&filter_);
    view_->setSortingEnabled(true);
    view_->sortByColumn(SignalTableModel::Name, Qt::AscendingOrder);
    view_->verticalHeader()->hide();
    auto* header = view_->horizontalHeader();
    header->setStretchLastSection(true);
    header->setSectionResizeMode(SignalTableModel::Pin, QHeaderView::Fixed);
    header->resizeSection(SignalTableModel::Pin, 34);
    header->resizeSection(SignalTableModel::Name, 170);
    header->resizeSection(SignalTableModel::Value, 80);
    header->resizeSection(SignalTableModel::Unit, 56);
    header->resizeSection(SignalTableModel::Quality, 120);
    view_->verticalHeader()->setDefaultSectionSize(view_->fontMetrics().height() + 6);
    view_->setSelectionBehavior(QAbstractItemView::SelectRows);
    view_->setDragEnabled(true);  // rows onto the board make a group there (edit mode)
    view_->setDragDropMode(QAbstractItemView::DragOnly);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(search_);
    layout->addWidget(view_);
}

}  // namespace fovea::runtime::app::gui
