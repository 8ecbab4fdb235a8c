#pragma once
// [doi]: how alarm state, pointer, focus region and pins become a degree of interest
// (doi_engine.h explains each source). Every key of the table is optional; these are
// the defaults. Plain data: any thread.

#include <cstdint>

#include "models/location.h"

namespace fovea::runtime::doi {

struct DoiSettings {
    enum class Region { None, Centre, Golden };

    models::Location where;
    double unacknowledged = 1.0;  // DOI of an unacknowledged alarm (before priority weighting)
    double returned_unacknowledged = 0.85;
    double acknowledged = 0.6;
    std::int64_t fade_ns = 30'000'000'000;  // after return to normal, fades to 0 over this long
    double lens_radius_px = 240;            // the pointer's magic lens reaches this far ...
    double lens_inner_px = 48;              // ... and gives full interest within this
    Region region = Region::None;           // a fixed focus area on screen
    double region_radius_px = 200;
    double region_weight = 0.5;
    double out_of_valid_range = 0.8;     // a group whose value left its valid range (7.4)
    double flood_attenuation = 0.7;      // during a flood, alarms other than first-out
    std::int64_t rise_ns = 150'000'000;  // smoothing time constants
    std::int64_t fall_ns = 800'000'000;
    double max_rate = 2.0;  // largest DOI change per second

    bool operator==(const DoiSettings&) const = default;
};

}  // namespace fovea::runtime::doi
