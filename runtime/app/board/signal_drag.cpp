#include "runtime/app/board/signal_drag.h"

namespace fovea::runtime::app::board {

QMimeData* signals_mime_data(const QStringList& names) {
    auto* data = new QMimeData;
    data->setData(kSignalsMimeType, names.join('\n').toUtf8());
    return data;
}

QStringList dragged_signals(const QMimeData& data) {
    if (!data.hasFormat(kSignalsMimeType)) return {};
    return QString::fromUtf8(data.data(kSignalsMimeType)).split('\n', Qt::SkipEmptyParts);
}

}  // namespace fovea::runtime::app::board
