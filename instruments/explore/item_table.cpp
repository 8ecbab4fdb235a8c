#include "instruments/explore/item_table.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "models/parallel.h"

namespace fovea::instruments::explore {

models::Expected<ItemTable, std::string> ItemTable::select(std::shared_ptr<const GridData> grid,
                                                           const std::vector<std::string>& names,
                                                           int threads) {
    ItemTable t;
    t.grid_ = std::move(grid);
    const GridData& g = *t.grid_;
    std::size_t first = 0;
    for (const std::string& name : names) {
        const std::size_t c = g.find(name);
        if (c == GridData::npos) return models::unexpected("no signal '" + name + "' in the data");
        t.columns_.push_back(c);
        first = std::max(first, g.columns[c].first);
    }
    t.first_ = std::min(first, g.count);
    t.size_ = names.empty() ? 0 : g.count - t.first_;
    t.ranges_.resize(t.columns_.size());
    models::parallel_for(t.columns_.size(), threads, [&t](std::size_t c, int) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (double v : t.column(c))
            if (!std::isnan(v)) lo = std::min(lo, v), hi = std::max(hi, v);
        if (lo > hi) lo = hi = std::numeric_limits<double>::quiet_NaN();
        t.ranges_[c] = {lo, hi};
    });
    return t;
}

std::optional<std::size_t> ItemTable::column_of(std::string_view name) const {
    for (std::size_t c = 0; c < columns_.size(); ++c)
        if (this->name(c) == name) return c;
    return std::nullopt;
}

std::optional<std::size_t> ItemTable::item_at(std::int64_t t_ns) const {
    if (size_ == 0 || t_ns < time(0)) return std::nullopt;
    const std::int64_t k = (t_ns - time(0)) / grid_->period_ns;
    return std::min(static_cast<std::size_t>(k), size_ - 1);
}

}  // namespace fovea::instruments::explore
