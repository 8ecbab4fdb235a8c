#pragma once
// Small item tables for the explore tests: columns given value by value on a 100 ms grid
// starting at 0, every column with a value from the first grid time.

#include <initializer_list>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "instruments/explore/grid.h"
#include "instruments/explore/item_table.h"

namespace fovea::instruments::explore::testing {

inline ItemTable make_table(std::vector<std::pair<std::string, std::vector<double>>> columns) {
    auto grid = std::make_shared<GridData>();
    grid->period_ns = 100'000'000;
    grid->count = columns.empty() ? 0 : columns[0].second.size();
    std::vector<std::string> names;
    for (auto& [name, values] : columns) {
        names.push_back(name);
        grid->columns.push_back({name, "", 0, std::move(values)});
    }
    auto table = ItemTable::select(std::move(grid), names);
    EXPECT_TRUE(table.has_value());
    return std::move(*table);
}

}  // namespace fovea::instruments::explore::testing
