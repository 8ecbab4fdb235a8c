#include "instruments/explore/grid.h"

#include <cassert>
#include <cmath>

namespace fovea::instruments::explore {

std::size_t GridData::find(std::string_view name) const {
    for (std::size_t c = 0; c < columns.size(); ++c)
        if (columns[c].name == name) return c;
    return npos;
}

namespace {

// The first multiple of `period` at or after t (division truncates towards zero, which
// for a negative t is already at or after it).
std::int64_t grid_at_or_after(std::int64_t t, std::int64_t period) {
    std::int64_t q = t / period;
    if (q * period < t) ++q;
    return q * period;
}

}  // namespace

GridResampler::GridResampler(std::vector<Signal> columns, std::int64_t period_ns) {
    assert(period_ns > 0);
    data_.period_ns = period_ns;
    for (auto& s : columns) data_.columns.push_back({std::move(s.name), std::move(s.unit), 0, {}});
    last_.assign(data_.columns.size(), std::numeric_limits<double>::quiet_NaN());
    seen_.assign(data_.columns.size(), 0);
}

void GridResampler::start(std::int64_t t_ns) {
    started_ = true;
    data_.origin_ns = grid_at_or_after(t_ns, data_.period_ns);
    next_ns_ = data_.origin_ns;
}

void GridResampler::emit_before(std::int64_t limit_ns) {
    while (next_ns_ < limit_ns) {
        for (std::size_t c = 0; c < data_.columns.size(); ++c) {
            GridColumn& column = data_.columns[c];
            if (!seen_[c]) column.first = data_.count + 1;
            column.values.push_back(last_[c]);
        }
        ++data_.count;
        next_ns_ += data_.period_ns;
    }
}

void GridResampler::add(std::size_t column, std::int64_t t_ns, double value) {
    assert(column < data_.columns.size());
    if (!started_) start(t_ns);
    emit_before(t_ns);  // grid times before this sample are final
    last_[column] = value;
    seen_[column] = 1;
}

void GridResampler::advance(std::int64_t t_ns) {
    if (started_) emit_before(t_ns);
}

GridData GridResampler::finish(std::int64_t end_ns) {
    if (started_ && end_ns < std::numeric_limits<std::int64_t>::max()) emit_before(end_ns + 1);
    for (std::size_t c = 0; c < data_.columns.size(); ++c)
        if (!seen_[c]) data_.columns[c].first = data_.count;
    GridData out = std::move(data_);
    data_ = GridData{.period_ns = out.period_ns};
    for (const auto& c : out.columns) data_.columns.push_back({c.name, c.unit, 0, {}});
    std::fill(last_.begin(), last_.end(), std::numeric_limits<double>::quiet_NaN());
    std::fill(seen_.begin(), seen_.end(), 0);
    started_ = false;
    return out;
}

}  // namespace fovea::instruments::explore
