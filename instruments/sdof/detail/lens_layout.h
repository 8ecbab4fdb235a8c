#pragma once
// The signal overview's focus+context layout for more signals than fit as legible tiles
// on a grid (issue #20 item 7.6: a 329-signal DBC drew 329 unreadable specks in the
// window's dock). Signals are listed in columns, grouped by message (their name before
// the last '.'), each group under a header line. A context signal is one row of legible
// minimum height (name, value, a thin sparkline); a focus signal is three rows high with
// a full sparkline, like the focus rows of a Table Lens (Rao and Card, CHI 1994), so the
// focus stays at full size and the context is compressed around it in place. When even
// that does not fit, groups without a focus signal collapse to one summary row
// (its name and count), biggest first, then the context of groups with focus folds
// into one row under their focus tiles ("+37 more"), the room left showing the most
// relevant of that context again; what still does not fit is counted
// on a last line instead of being drawn too small to read.
// Plain geometry, any thread.

#include <cstddef>
#include <span>
#include <vector>

#include <QRect>
#include <QSize>

namespace fovea::instruments::sdof::detail {

struct LensTile {
    std::size_t group = 0;  // index into the groups, numbered by first appearance
    bool focus = false;     // sharp: drawn three rows high
    float relevance = 0;    // folded context keeps its most relevant signals shown
};

struct LensLabel {
    enum class Kind {
        Header,     // the group's name above its signals (repeated atop a new column)
        Collapsed,  // the group's name and how many signals it holds, none of them drawn
        Folded,     // under a group's focus tiles: how many of its other signals are not drawn
        More,       // `count` signals that did not fit at all
    };
    Kind kind = Kind::Header;
    QRect rect;
    std::size_t group = 0;
    std::size_t count = 0;
};

struct LensLayout {
    std::vector<QRect> tiles;  // per tile; empty when collapsed or left out
    std::vector<LensLabel> labels;
    int row_height = 0;  // of a context row
};

// Rows are never lower than this: two lines of 8-pixel text and a 9-pixel sparkline.
inline constexpr int kLensMinRow = 34;
// Columns never narrower than this (about 22 characters of the name at 8 pixels).
inline constexpr int kLensMinColumn = 120;

// `group_count` is one more than the largest LensTile::group.
LensLayout lens_layout(std::span<const LensTile> tiles, std::size_t group_count, QSize panel);

}  // namespace fovea::instruments::sdof::detail
