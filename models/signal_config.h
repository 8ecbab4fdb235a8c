#pragma once
// [[signal]]: declares a signal no source defines, or overrides what its source says
// about it (unit, range, expected period, description). Applied to the registry when a
// session is built (runtime/session.cpp). Plain data: any thread.

#include <cstdint>
#include <optional>
#include <string>

#include "models/location.h"

namespace fovea::models {

struct SignalConfig {
    Location where;
    std::string name;
    std::optional<std::string> unit;
    std::optional<double> min;
    std::optional<double> max;
    std::optional<std::int64_t> period_ns;
    std::optional<std::string> description;

    bool operator==(const SignalConfig&) const = default;
};

}  // namespace fovea::models
