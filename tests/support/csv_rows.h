#pragma once
// Rows of the CSV files fovea writes (journal, samples), picked by their time.

#include <sstream>
#include <string>

namespace fovea::testing {

// The header and the rows of `csv` whose time (the first column, in seconds) less
// `origin_s` lies in [from_s, to_s]. The columns have microseconds: a time within half of
// one of a bound is the bound (the subtraction of an epoch origin leaves ~1e-7 s of error).
inline std::string rows_between(const std::string& csv, double from_s, double to_s,
                                double origin_s = 0) {
    std::istringstream in(csv);
    std::string line, kept;
    std::getline(in, line);
    kept = line + "\n";
    while (std::getline(in, line)) {
        const double t = std::stod(line.substr(0, line.find(','))) - origin_s;
        if (t >= from_s - 0.5e-6 && t <= to_s + 0.5e-6) kept += line + "\n";
    }
    return kept;
}

}  // namespace fovea::testing
