#pragma once
// Byte-level helpers shared by the volume readers (private to models/volume).

#include <cstdint>
#include <filesystem>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "models/diagnostic.h"
#include "models/volume/volume.h"

namespace fovea::models::volume::detail {

// The whole file; false with `why` set when it cannot be read.
bool read_file(const std::filesystem::path& file, std::vector<std::uint8_t>& out, std::string& why);
// A data file a header names (NRRD "data file", MetaImage ElementDataFile): `name` read
// from the header's folder `dir`, and only from there or below. A volume from elsewhere
// must not make Fovea read files its user never named, so an absolute name, or one that
// leads out of `dir` (through "..", or a symbolic link), is refused with `why`. `file` is
// set to the path tried, for messages.
bool read_detached(const std::filesystem::path& dir, const std::string& name,
                   std::filesystem::path& file, std::vector<std::uint8_t>& out, std::string& why);
bool is_gzip(std::span<const std::uint8_t> bytes);
// Inflates gzip (all members) or zlib data; false with `why` on corrupt or truncated input.
bool inflate_all(std::span<const std::uint8_t> in, std::vector<std::uint8_t>& out,
                 std::string& why);
// `count` voxels of type `t` from `in` (which must hold count * voxel_bytes(t) bytes).
void decode_voxels(const std::uint8_t* in, std::size_t count, VoxelType t, bool big_endian,
                   float* out);

// Message text from pieces (models do not use fmt).
template <class... A>
std::string str(const A&... a) {
    std::ostringstream o;
    (o << ... << a);
    return o.str();
}

inline Diagnostic located(const std::string& file, int line, std::string message) {
    return {Diagnostic::Level::Error, file, line, 0, std::move(message)};
}
inline bool host_is_big_endian() {
    const std::uint16_t one = 1;
    return *reinterpret_cast<const std::uint8_t*>(&one) == 0;
}

}  // namespace fovea::models::volume::detail
