#include "runtime/byte_size.h"

#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>

namespace fovea::runtime {

std::optional<std::uint64_t> parse_byte_size(std::string_view text) {
    const std::string s(text);
    char* end = nullptr;
    const double value = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || !std::isfinite(value) || value < 0) return std::nullopt;
    std::string_view unit(end);
    while (!unit.empty() && unit.front() == ' ') unit.remove_prefix(1);
    static const std::pair<std::string_view, double> kUnits[] = {{"", 1},
                                                                 {"B", 1},
                                                                 {"kB", 1e3},
                                                                 {"KB", 1e3},
                                                                 {"MB", 1e6},
                                                                 {"GB", 1e9},
                                                                 {"KiB", 1024.0},
                                                                 {"MiB", 1024.0 * 1024},
                                                                 {"GiB", 1024.0 * 1024 * 1024}};
    for (const auto& [name, factor] : kUnits)
        if (unit == name) {
            const double bytes = value * factor;
            if (bytes > 1e18) return std::nullopt;
            return static_cast<std::uint64_t>(std::llround(bytes));
        }
    return std::nullopt;
}

}  // namespace fovea::runtime
