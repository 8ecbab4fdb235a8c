#pragma once
// Signals resampled on one time grid: the raw material of the explore panel's items
// (issue #22 item 1). Grid time k is origin + k * period, at whole multiples of the
// period in data time, so two collections of the same log always share their grid
// times whichever signals they hold. A signal's value at a grid time is its last sample
// at or before that time (a Bad sample's NaN included); before its first sample it has
// none (NaN, and `first` says where its values begin).
// Plain data: any thread; built by one thread (GridResampler), then shared immutable.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace fovea::instruments::explore {

struct GridColumn {
    std::string name;
    std::string unit;
    // The first grid index with a value (at or after the signal's first sample);
    // `values.size()` when the signal never had a sample.
    std::size_t first = 0;
    std::vector<double> values;  // one per grid time; NaN before `first`
};

struct GridData {
    std::int64_t origin_ns = 0;  // grid time of index 0, a multiple of period_ns
    std::int64_t period_ns = 100'000'000;
    std::size_t count = 0;  // grid times
    std::vector<GridColumn> columns;

    std::int64_t time(std::size_t index) const {
        return origin_ns + static_cast<std::int64_t>(index) * period_ns;
    }
    // Index of the column named `name`; npos when there is none.
    std::size_t find(std::string_view name) const;
    static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
};

// Builds GridData from samples delivered in data order (the engine's order: time never
// goes back across all signals). A grid time is final once a sample after it arrives
// or data time passes it, since only then is "the last sample at or before it" known.
// Thread contract: one thread (the engine's, through an observer, or a test).
class GridResampler {
  public:
    struct Signal {
        std::string name;
        std::string unit;
    };
    GridResampler(std::vector<Signal> columns, std::int64_t period_ns);

    // A sample of signal `column` (index into the constructor's list).
    void add(std::size_t column, std::int64_t t_ns, double value);
    // Data time reached t_ns: grid times before it are final (samples stamped t_ns may
    // still come).
    void advance(std::int64_t t_ns);
    // The data ended at end_ns (the newest sample or mark): grid times up to it
    // inclusive are final. The resampler is empty afterwards.
    GridData finish(std::int64_t end_ns);

    std::size_t grid_times() const { return data_.count; }

  private:
    // Appends rows for every grid time before `limit` (exclusive).
    void emit_before(std::int64_t limit_ns);
    void start(std::int64_t t_ns);

    GridData data_;
    std::vector<double> last_;
    std::vector<char> seen_;
    bool started_ = false;
    std::int64_t next_ns_ = 0;  // the next grid time to emit
};

}  // namespace fovea::instruments::explore
