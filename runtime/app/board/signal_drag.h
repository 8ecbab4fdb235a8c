#pragma once
// Signals dragged from the signal browser onto the board (edit mode, issue #20 item 5):
// the MIME type both sides agree on and its encoding, the signals' names one a line.
// Thread contract: GUI thread only.

#include <QMimeData>
#include <QStringList>

namespace fovea::runtime::app::board {

inline constexpr char kSignalsMimeType[] = "application/x-fovea-signals";

// The drag's data for `names`, in their order (the caller owns it, as Qt's drags do).
QMimeData* signals_mime_data(const QStringList& names);
// The names a drag carries; none when it carries no signals.
QStringList dragged_signals(const QMimeData& data);

}  // namespace fovea::runtime::app::board
