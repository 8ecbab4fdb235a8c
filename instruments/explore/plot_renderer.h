#pragma once
// The parallel-coordinates rasteriser (thesis 5.4; issue #22 items 2 and 5). Every
// item is a polyline across the axes, drawn with DOI-based opacity into float
// accumulation buffers, one for context (weight 1 - doi) and one for focus (weight
// doi), then shaded (density.h): focus opaque and in colour, context faint and grey,
// overdraw reading as density. Histograms of all items and of the focus lie over each
// axis (5.3.1).
//
// How it gets fast. Between two axes every segment runs from the left axis to the
// right one, so a segment is its two end rows: the items of a strip are binned by
// (left row, right row) and each bin is drawn once with the bins' summed weights (as
// in Novotny and Hauser, "Outlier-preserving focus+context visualization in parallel
// coordinates", IEEE TVCG 12(5), 2006). A bin is drawn column by column into a
// column-sized buffer that stays in the L1 cache: a 1-pixel-wide line covers, in a
// column, the rows between y - h/2 and y + h/2 with h = 1 + |slope|, which is added as
// two fractional steps at its ends and turned into coverage by one prefix sum per
// column (box-filtered: antialiased, whatever the slope). The cost is lines x columns,
// so at full quality a strip buffer with more than 2^14 non-empty bins (10^6 items of
// smooth signals fill ~650 k of a 850-row strip's 720 k) draws its dense regions as
// bands, as Novotny and Hauser do: its bins are grouped in cells 8 x 8 bins; a cell
// holding at least 8 lines becomes one band through their weighted mean rows, as high
// at each axis as their rows spread there (so a bundle meeting at a point stays
// pointed), with their summed ink; sparser cells (the outliers) keep their exact lines.
// A strip then draws at most 2^14 lines per buffer or one band or 7 lines per cell:
// 10^6 items x 10 axes at 1600 x 900 draw 212 k lines instead of 6.0 M; on 4 of those
// axes at 800 x 450 the picture moves by half a level on average against exact lines
// (0.4 % of pixels by more than 16 levels). The preview (5.4
// "progressive rendering") subsamples the items (each drawn with the weight of those
// it stands for, so densities match), bins them by rows 8 pixels high (each bin a band
// that high, so a strip has at most (rows / 8)^2 lines whatever the data), and adds
// whole-pixel runs in one column of four (shown four times, each run as high as the
// line's rise over the four), without antialiasing.
// Strips are cached by what they depend on (5.4 "exploiting coherence"): after a flip,
// scale or pan of one axis only the two strips beside it are drawn again. Strips are
// binned and their column blocks drawn on the shared pool's threads.
// Thread contract: one thread at a time per renderer (the panel's render thread).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "instruments/explore/axes.h"
#include "instruments/explore/geometry.h"
#include "instruments/explore/image.h"
#include "instruments/explore/item_table.h"

namespace fovea::instruments::explore {

enum class Quality { Preview, Full };

struct PlotRequest {
    const ItemTable* table = nullptr;
    std::uint64_t table_version = 0;  // changes whenever *table does (strip cache)
    std::span<const float> doi;       // per item; empty: no brush (all context)
    std::uint64_t doi_version = 0;    // changes whenever doi does
    std::vector<AxisView> axes;
    Mapping mapping = Mapping::MinMax;
    int width = 800, height = 450;
    PlotMargins margins;
    Quality quality = Quality::Full;
    int histogram_bins = 24;               // 0: no histograms
    std::size_t preview_items = 1u << 17;  // the preview draws at most about this many
    int threads = 2;
    PlotStyle style;
};

struct PlotStats {
    std::size_t strips_drawn = 0, strips_reused = 0;
    std::size_t lines = 0;  // bins drawn in the strips drawn
    std::size_t items_drawn = 0;
};

class PlotRenderer {
  public:
    PlotRenderer();
    ~PlotRenderer();
    PlotRenderer(const PlotRenderer&) = delete;
    PlotRenderer& operator=(const PlotRenderer&) = delete;

    // Renders into `out` (resized to the request's size).
    void render(const PlotRequest& request, Image& out);
    const PlotStats& stats() const { return stats_; }
    // Forgets cached strips (the next render draws every strip).
    void clear_cache();

  private:
    struct State;
    std::unique_ptr<State> state_;
    PlotStats stats_;
};

}  // namespace fovea::instruments::explore
