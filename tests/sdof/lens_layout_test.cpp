// The overview's focus+context layout for hundreds of signals (issue #20 item 7.6): every
// signal is drawn legibly, folded into its collapsed group's row, or counted on the last
// line; focus stays large; groups stay together; nothing overlaps or leaves the panel.
#include "instruments/sdof/detail/lens_layout.h"

#include <gtest/gtest.h>

#include <map>
#include <vector>

namespace fovea::instruments::sdof::detail {
namespace {

// 329 signals in 100 messages of 1 to 7 signals (as a real DBC has), three of them focus.
std::vector<LensTile> dbc_like() {
    std::vector<LensTile> tiles;
    for (std::size_t g = 0; tiles.size() < 329; ++g)
        for (std::size_t k = 0; k < 1 + (g * 5) % 7 && tiles.size() < 329; ++k)
            tiles.push_back({.group = g, .focus = false});
    tiles[40].focus = tiles[41].focus = tiles[200].focus = true;
    return tiles;
}

std::size_t groups_of(const std::vector<LensTile>& tiles) {
    return tiles.back().group + 1;
}

struct Accounting {
    std::size_t shown = 0, collapsed = 0, folded = 0, more = 0;
};

// Checks the invariants every layout keeps and counts where the signals went.
Accounting check(const std::vector<LensTile>& tiles, const LensLayout& l, QSize panel) {
    Accounting a;
    const QRect whole(QPoint(0, 0), panel);
    std::vector<QRect> drawn;
    std::map<std::size_t, bool> collapsed;
    for (const LensLabel& label : l.labels) {
        EXPECT_TRUE(whole.contains(label.rect)) << label.rect.x() << "," << label.rect.y();
        drawn.push_back(label.rect);
        if (label.kind == LensLabel::Kind::Collapsed) {
            a.collapsed += label.count;
            collapsed[label.group] = true;
        }
        if (label.kind == LensLabel::Kind::Folded) a.folded += label.count;
        if (label.kind == LensLabel::Kind::More) a.more += label.count;
    }
    std::map<std::size_t, QPoint> last_of_group;
    for (std::size_t i = 0; i < tiles.size(); ++i) {
        const QRect& r = l.tiles[i];
        if (r.isEmpty()) continue;
        ++a.shown;
        EXPECT_TRUE(whole.contains(r)) << i;
        EXPECT_GE(r.width(), kLensMinColumn) << i;
        EXPECT_GE(l.row_height, kLensMinRow);
        if (tiles[i].focus) {
            EXPECT_GE(r.height(), 3 * l.row_height) << i;
        } else {
            EXPECT_EQ(r.height(), l.row_height) << i;
        }
        EXPECT_FALSE(collapsed.contains(tiles[i].group)) << i;
        // A group's signals follow each other down a column and on into the next one.
        if (const auto before = last_of_group.find(tiles[i].group); before != last_of_group.end()) {
            EXPECT_TRUE(r.x() > before->second.x() ||
                        (r.x() == before->second.x() && r.y() > before->second.y()))
                << i;
        }
        last_of_group[tiles[i].group] = r.topLeft();
        drawn.push_back(r);
    }
    for (std::size_t i = 0; i < drawn.size(); ++i)
        for (std::size_t j = i + 1; j < drawn.size(); ++j)
            EXPECT_FALSE(drawn[i].intersects(drawn[j])) << i << " and " << j;
    EXPECT_EQ(a.shown + a.collapsed + a.folded + a.more, tiles.size());
    return a;
}

TEST(LensLayout, ALargeDisplayShowsEverySignalWithRoomToSpare) {
    const auto tiles = dbc_like();
    const QSize panel(1920, 1080);
    const LensLayout l = lens_layout(tiles, groups_of(tiles), panel);
    const Accounting a = check(tiles, l, panel);
    EXPECT_EQ(a.shown, tiles.size());
    EXPECT_EQ(a.collapsed, 0u);
    EXPECT_GT(l.row_height, kLensMinRow);
}

TEST(LensLayout, ADockCollapsesContextGroupsButNeverTheFocus) {
    const auto tiles = dbc_like();
    const QSize panel(600, 1000);
    const LensLayout l = lens_layout(tiles, groups_of(tiles), panel);
    const Accounting a = check(tiles, l, panel);
    EXPECT_GT(a.collapsed, 0u);
    EXPECT_EQ(a.more, 0u);  // one row per message fits
    EXPECT_EQ(l.row_height, kLensMinRow);
    for (std::size_t i : {40u, 41u, 200u}) EXPECT_FALSE(l.tiles[i].isEmpty()) << i;
    // The focus groups' other signals stay listed around the focus.
    for (std::size_t i = 0; i < tiles.size(); ++i)
        if (tiles[i].group == tiles[40].group || tiles[i].group == tiles[200].group) {
            EXPECT_FALSE(l.tiles[i].isEmpty()) << i;
        }
}

TEST(LensLayout, WhatCannotBeShownIsCountedNotShrunk) {
    const auto tiles = dbc_like();
    const QSize panel(260, 200);
    const LensLayout l = lens_layout(tiles, groups_of(tiles), panel);
    const Accounting a = check(tiles, l, panel);
    EXPECT_GT(a.more, 0u);
    EXPECT_EQ(l.row_height, kLensMinRow);
}

TEST(LensLayout, NothingToLayOut) {
    EXPECT_TRUE(lens_layout({}, 0, QSize(400, 300)).tiles.empty());
    const std::vector<LensTile> one{{.group = 0, .focus = true}};
    const LensLayout l = lens_layout(one, 1, QSize(0, 0));
    ASSERT_EQ(l.tiles.size(), 1u);
    EXPECT_TRUE(l.tiles[0].isEmpty());
}

}  // namespace
}  // namespace fovea::instruments::sdof::detail
