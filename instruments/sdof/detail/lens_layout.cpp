#include "instruments/sdof/detail/lens_layout.h"

#include <algorithm>
#include <numeric>

namespace fovea::instruments::sdof::detail {

namespace {

constexpr int kGap = 3;            // between rows and between columns
constexpr int kHeaderHeight = 14;  // a group's name line
constexpr int kMaxRow = 56;        // a grid cell this high reads well: overview.cpp's switch
constexpr int kPreferredColumn = 220;
constexpr int kFocusRows = 3;

constexpr std::size_t kAll = static_cast<std::size_t>(-1);

struct Group {
    std::vector<std::size_t> tiles;
    std::size_t focus = 0;
    std::size_t context = 0;           // tiles - focus
    std::size_t context_shown = kAll;  // the most relevant this many; the rest folded
    std::size_t folded() const { return context - std::min(context, context_shown); }
    bool collapsed() const { return focus == 0 && context_shown == 0; }
};

// The column-major flow of the groups at one row height. Returns how many signals did not
// fit (0: everything did); with `out`, also where each went, the last column then keeping
// room at its bottom for the line that counts them.
class Flow {
  public:
    // rank[i]: tile i's place among its group's context tiles by relevance (0: most).
    Flow(QSize panel, int columns, int row, std::span<const LensTile> tiles,
         const std::vector<std::size_t>& rank, bool reserve)
        : panel_(panel),
          columns_(columns),
          row_(row),
          width_((panel.width() - (columns - 1) * kGap) / columns),
          tiles_(tiles),
          rank_(rank),
          reserve_(reserve) {}

    std::size_t run(const std::vector<Group>& groups, LensLayout* out) {
        out_ = out;
        for (std::size_t g = 0; g < groups.size(); ++g) {
            const Group& group = groups[g];
            if (group.tiles.empty()) continue;
            if (group.collapsed()) {
                if (!place(row_)) return left_out(groups, g, 0);
                label(LensLabel::Kind::Collapsed, row_, g, group.tiles.size());
                continue;
            }
            bool first = true;
            for (std::size_t k = 0; k < group.tiles.size(); ++k) {
                if (!shown(group, group.tiles[k])) continue;  // in the folded row
                const int h = height(group.tiles[k]);
                // A header never ends a column without a signal under it.
                const bool header = first || y_ == 0;
                const int needed = header ? kHeaderHeight + kGap + h : h;
                if (!place(needed)) return left_out(groups, g, k);
                if (header) label(LensLabel::Kind::Header, kHeaderHeight, g, 0);
                if (out_) out_->tiles[group.tiles[k]] = QRect(x(), y_, width_, h);
                y_ += h + kGap;
                first = false;
            }
            if (group.folded() > 0) {
                if (!place(row_)) return left_out(groups, g, group.tiles.size());
                label(LensLabel::Kind::Folded, row_, g, group.folded());
            }
        }
        return 0;
    }

  private:
    bool shown(const Group& group, std::size_t tile) const {
        return tiles_[tile].focus || rank_[tile] < group.context_shown;
    }
    int height(std::size_t tile) const {
        return tiles_[tile].focus ? kFocusRows * row_ + (kFocusRows - 1) * kGap : row_;
    }
    int x() const { return column_ * (width_ + kGap); }
    int bottom() const {
        const bool last = column_ + 1 == columns_;
        return panel_.height() - (last && out_ && reserve_ ? kHeaderHeight + kGap : 0);
    }
    // Moves to the next column when `needed` does not fit below y_; false when no column is
    // left. A new column starts at the top.
    bool place(int needed) {
        if (y_ + needed <= bottom()) return true;
        if (y_ == 0 || column_ + 1 >= columns_) return false;
        ++column_;
        y_ = 0;
        return y_ + needed <= bottom();
    }
    void label(LensLabel::Kind kind, int h, std::size_t group, std::size_t count) {
        if (out_) out_->labels.push_back({kind, QRect(x(), y_, width_, h), group, count});
        y_ += h + kGap;
    }
    // The signals not shown from tile k of group g on, its folded ones included.
    std::size_t left_out(const std::vector<Group>& groups, std::size_t g, std::size_t k) {
        const Group& group = groups[g];
        std::size_t n = group.collapsed() ? group.tiles.size() : group.folded();
        if (!group.collapsed())
            for (std::size_t i = k; i < group.tiles.size(); ++i) n += shown(group, group.tiles[i]);
        for (std::size_t i = g + 1; i < groups.size(); ++i) n += groups[i].tiles.size();
        if (out_)
            out_->labels.push_back(
                {LensLabel::Kind::More,
                 QRect(x(), panel_.height() - kHeaderHeight, width_, kHeaderHeight), g, n});
        return n;
    }

    QSize panel_;
    int columns_, row_, width_;
    int column_ = 0, y_ = 0;
    std::span<const LensTile> tiles_;
    const std::vector<std::size_t>& rank_;
    bool reserve_;  // keep the last column's bottom line for the count
    LensLayout* out_ = nullptr;
};

}  // namespace

LensLayout lens_layout(std::span<const LensTile> tiles, std::size_t group_count, QSize panel) {
    LensLayout out;
    out.tiles.assign(tiles.size(), QRect());
    if (tiles.empty() || panel.width() <= 0 || panel.height() <= 0) return out;
    std::vector<Group> groups(group_count);
    for (std::size_t i = 0; i < tiles.size(); ++i) {
        Group& g = groups[tiles[i].group];
        g.tiles.push_back(i);
        (tiles[i].focus ? g.focus : g.context) += 1;
    }
    std::vector<std::size_t> rank(tiles.size(), 0);
    for (const Group& g : groups) {
        std::vector<std::size_t> context;
        for (std::size_t i : g.tiles)
            if (!tiles[i].focus) context.push_back(i);
        std::stable_sort(context.begin(), context.end(), [&](std::size_t a, std::size_t b) {
            return tiles[a].relevance > tiles[b].relevance;
        });
        for (std::size_t r = 0; r < context.size(); ++r) rank[context[r]] = r;
    }

    const int max_columns = std::max(1, (panel.width() + kGap) / (kLensMinColumn + kGap));
    const int preferred =
        std::clamp((panel.width() + kGap) / (kPreferredColumn + kGap), 1, max_columns);
    auto fits = [&](int columns, int row) {
        return Flow(panel, columns, row, tiles, rank, false).run(groups, nullptr) == 0;
    };
    auto finish = [&](int columns, int row, bool reserve) {
        Flow(panel, columns, row, tiles, rank, reserve).run(groups, &out);
        out.row_height = row;
        return out;
    };
    // The tallest rows that fit, in as few (wide) columns as that allows.
    for (int row = kMaxRow; row >= kLensMinRow; row -= 2)
        for (int columns = preferred; columns <= max_columns; ++columns)
            if (fits(columns, row)) return finish(columns, row, false);
    const auto fits_smallest = [&] { return fits(max_columns, kLensMinRow); };
    // Too many at the minimum: groups without focus collapse to a row each, biggest first.
    std::vector<std::size_t> order(groups.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return groups[a].tiles.size() > groups[b].tiles.size();
    });
    for (std::size_t g : order) {
        if (groups[g].focus > 0) continue;
        groups[g].context_shown = 0;
        if (fits_smallest()) return finish(max_columns, kLensMinRow, false);
    }
    // Then the context around the focus folds into a row under it, again biggest first...
    std::vector<std::size_t> folded;
    for (std::size_t g : order) {
        if (groups[g].focus == 0 || groups[g].context == 0) continue;
        groups[g].context_shown = 0;
        folded.push_back(g);
        if (fits_smallest()) break;
    }
    if (!fits_smallest()) return finish(max_columns, kLensMinRow, true);  // the rest counted
    // ... and the room left shows the most relevant of it again, last folded first.
    for (auto g = folded.rbegin(); g != folded.rend(); ++g) {
        std::size_t lo = 0, hi = groups[*g].context;  // lo fits
        while (lo < hi) {
            const std::size_t mid = (lo + hi + 1) / 2;
            groups[*g].context_shown = mid;
            if (fits_smallest())
                lo = mid;
            else
                hi = mid - 1;
        }
        groups[*g].context_shown = lo;
    }
    return finish(max_columns, kLensMinRow, false);
}

}  // namespace fovea::instruments::sdof::detail
