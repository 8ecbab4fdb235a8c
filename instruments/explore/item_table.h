#pragma once
// The items of the explore panel (issue #22 item 1): the grid times at which every
// chosen signal has had a sample, each with the chosen signals' values there. Columns
// are views into a shared GridData (no copy), so choosing other signals is cheap.
// Immutable after select(): any thread.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "instruments/explore/grid.h"
#include "models/expected.h"

namespace fovea::instruments::explore {

// A column's extent over the items, NaN values left out. When every value is NaN (or
// there are no items), min and max are NaN.
struct ValueRange {
    double min = 0.0, max = 0.0;
    bool empty() const { return !(min <= max); }
};

class ItemTable {
  public:
    ItemTable() = default;
    // The items of `names` (grid column names, in this order; a name may repeat). The
    // error names the first name the grid does not have.
    static models::Expected<ItemTable, std::string> select(std::shared_ptr<const GridData> grid,
                                                           const std::vector<std::string>& names,
                                                           int threads = 2);

    std::size_t size() const { return size_; }
    std::size_t column_count() const { return columns_.size(); }
    std::span<const double> column(std::size_t c) const {
        return {grid_->columns[columns_[c]].values.data() + first_, size_};
    }
    const std::string& name(std::size_t c) const { return grid_->columns[columns_[c]].name; }
    const std::string& unit(std::size_t c) const { return grid_->columns[columns_[c]].unit; }
    const ValueRange& range(std::size_t c) const { return ranges_[c]; }
    // The table's first column with this name.
    std::optional<std::size_t> column_of(std::string_view name) const;

    std::int64_t time(std::size_t item) const { return grid_->time(first_ + item); }
    std::int64_t period_ns() const { return grid_ ? grid_->period_ns : 0; }
    // The item whose grid time is the last at or before t; nullopt before the first item.
    std::optional<std::size_t> item_at(std::int64_t t_ns) const;
    const std::shared_ptr<const GridData>& grid() const { return grid_; }

  private:
    std::shared_ptr<const GridData> grid_;
    std::vector<std::size_t> columns_;  // grid column indices
    std::vector<ValueRange> ranges_;
    std::size_t first_ = 0;  // grid index of item 0
    std::size_t size_ = 0;
};

}  // namespace fovea::instruments::explore
