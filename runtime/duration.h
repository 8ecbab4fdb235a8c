#pragma once
// Durations as people write them: "250us", "100ms", "1.5s", "2min", "1h", or a bare
// number of seconds. Used by project files and the command line alike.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace fovea::runtime {

// Nanoseconds, or nullopt when the text is not a duration (negative ones included).
std::optional<std::int64_t> parse_duration(std::string_view text);
// "1.5s", "100ms", "2min": the shortest exact form, for messages.
std::string format_duration(std::int64_t ns);

}  // namespace fovea::runtime
