#pragma once
// Sizes as people write them: "64MB", "1.5GiB", "500kB", "4096" (bytes), decimal and
// binary units as IEC 80000-13, a space before the unit allowed. Used by project files
// ([record] max_file_size) and the command line (--buffer-size) alike.

#include <cstdint>
#include <optional>
#include <string_view>

namespace fovea::runtime {

// Bytes, or nullopt when the text is not a size (negative ones and more than 10^18
// included).
std::optional<std::uint64_t> parse_byte_size(std::string_view text);

}  // namespace fovea::runtime
