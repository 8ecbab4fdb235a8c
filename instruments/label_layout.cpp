#include "instruments/label_layout.h"

#include <algorithm>
#include <numeric>

namespace fovea::instruments {

std::vector<double> place_labels(std::span<const double> desired, double extent, double lo,
                                 double hi) {
    const std::size_t n = desired.size();
    std::vector<double> out(n);
    if (n == 0) return out;
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return desired[a] < desired[b]; });

    // A cluster holds consecutive labels (in sorted order) packed `extent` apart; its
    // start minimises the squared displacement: mean of (wish_i - i * extent).
    struct Cluster {
        std::size_t first, count;
        double sum;  // sum of (desired - offset within the cluster)
        double start() const { return sum / static_cast<double>(count); }
    };
    const double min_start = lo + extent / 2;
    const double max_end = hi - extent / 2;
    auto clamped_start = [&](const Cluster& c) {
        const double length = extent * static_cast<double>(c.count - 1);
        double s = c.start();
        if (max_end - min_start >= length) s = std::clamp(s, min_start, max_end - length);
        return s;
    };
    std::vector<Cluster> clusters;
    for (std::size_t k = 0; k < n; ++k) {
        clusters.push_back({k, 1, desired[order[k]]});
        // Merge backwards while the previous cluster's end reaches into this one.
        while (clusters.size() > 1) {
            Cluster& cur = clusters.back();
            Cluster& prev = clusters[clusters.size() - 2];
            const double prev_end =
                clamped_start(prev) + extent * static_cast<double>(prev.count - 1);
            if (prev_end + extent <= clamped_start(cur) + 1e-9) break;
            // Shift cur's wishes by prev.count slots, then fold into prev.
            prev.sum = (prev.sum + cur.sum -
                        extent * static_cast<double>(prev.count) * static_cast<double>(cur.count));
            prev.count += cur.count;
            clusters.pop_back();
        }
    }
    for (const Cluster& c : clusters) {
        const double s = clamped_start(c);
        for (std::size_t i = 0; i < c.count; ++i)
            out[order[c.first + i]] = s + extent * static_cast<double>(i);
    }
    return out;
}

}  // namespace fovea::instruments
