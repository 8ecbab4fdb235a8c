#include "models/volume/detail/raw_io.h"

#include <algorithm>
#include <cstring>
#include <fstream>

#include <zlib.h>

#include "models/written_path.h"

namespace fovea::models::volume::detail {

bool read_file(const std::filesystem::path& file, std::vector<std::uint8_t>& out,
               std::string& why) {
    std::error_code ec;
    const auto status = std::filesystem::status(file, ec);
    if (!std::filesystem::exists(status)) {
        why = "no such file";
        return false;
    }
    // A folder opens as a stream on Linux, and its size reads as -1 (found by make fuzz:
    // a header naming "data file: ." asked for 2^64 bytes).
    if (!std::filesystem::is_regular_file(status)) {
        why = "not a regular file";
        return false;
    }
    std::ifstream in(file, std::ios::binary | std::ios::ate);
    const std::streamoff end = in ? static_cast<std::streamoff>(in.tellg()) : -1;
    if (end < 0) {
        why = "cannot read the file";
        return false;
    }
    const auto size = static_cast<std::size_t>(end);
    out.resize(size);
    in.seekg(0);
    if (size > 0 &&
        !in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(size))) {
        why = "read error";
        return false;
    }
    return true;
}

bool read_detached(const std::filesystem::path& dir, const std::string& name,
                   std::filesystem::path& file, std::vector<std::uint8_t>& out, std::string& why) {
    const WrittenPath written = resolve_written_path(dir, name);
    file = written.path;
    if (written.absolute) {
        why = "an absolute path; a header names only files in its own folder";
        return false;
    }
    if (written.escape != PathEscape::None) {
        why = str("outside the header's folder (", escape_reason(written),
                  "); a header names only files in its own folder");
        return false;
    }
    return read_file(file, out, why);
}

bool is_gzip(std::span<const std::uint8_t> bytes) {
    return bytes.size() >= 2 && bytes[0] == 0x1f && bytes[1] == 0x8b;
}

bool inflate_all(std::span<const std::uint8_t> in, std::vector<std::uint8_t>& out,
                 std::string& why) {
    z_stream zs{};
    // 15 + 32: zlib or gzip, detected from the header (zlib manual, inflateInit2).
    if (inflateInit2(&zs, 15 + 32) != Z_OK) {
        why = "zlib could not start";
        return false;
    }
    out.clear();
    out.resize(std::max<std::size_t>(in.size() * 4, 1 << 16));
    zs.next_in = const_cast<Bytef*>(in.data());
    zs.avail_in = static_cast<uInt>(in.size());
    std::size_t produced = 0;
    int rc = Z_OK;
    for (;;) {
        if (produced == out.size()) out.resize(out.size() * 2);
        zs.next_out = out.data() + produced;
        zs.avail_out = static_cast<uInt>(std::min<std::size_t>(out.size() - produced, 1u << 30));
        const uInt before = zs.avail_out;
        rc = inflate(&zs, Z_NO_FLUSH);
        produced += before - zs.avail_out;
        if (rc == Z_STREAM_END) {
            // RFC 1952 section 2.2: a gzip file may hold several members back to back.
            if (zs.avail_in > 0 && is_gzip({zs.next_in, zs.avail_in})) {
                inflateReset(&zs);
                continue;
            }
            break;
        }
        if (rc == Z_BUF_ERROR && zs.avail_in == 0) {
            why = "compressed data is truncated";
            inflateEnd(&zs);
            return false;
        }
        if (rc != Z_OK && rc != Z_BUF_ERROR) {
            why = std::string("compressed data is corrupt (") + (zs.msg ? zs.msg : "zlib error") +
                  ")";
            inflateEnd(&zs);
            return false;
        }
    }
    inflateEnd(&zs);
    out.resize(produced);
    return true;
}

namespace {
template <class T>
void decode_as(const std::uint8_t* in, std::size_t count, bool swap, float* out) {
    for (std::size_t i = 0; i < count; ++i) {
        std::uint8_t b[sizeof(T)];
        std::memcpy(b, in + i * sizeof(T), sizeof(T));
        if (swap)
            for (std::size_t k = 0; k < sizeof(T) / 2; ++k) std::swap(b[k], b[sizeof(T) - 1 - k]);
        T v;
        std::memcpy(&v, b, sizeof(T));
        out[i] = static_cast<float>(v);
    }
}
}  // namespace

void decode_voxels(const std::uint8_t* in, std::size_t count, VoxelType t, bool big_endian,
                   float* out) {
    const bool swap = big_endian != host_is_big_endian();
    switch (t) {
        case VoxelType::UInt8:
            decode_as<std::uint8_t>(in, count, false, out);
            break;
        case VoxelType::Int8:
            decode_as<std::int8_t>(in, count, false, out);
            break;
        case VoxelType::UInt16:
            decode_as<std::uint16_t>(in, count, swap, out);
            break;
        case VoxelType::Int16:
            decode_as<std::int16_t>(in, count, swap, out);
            break;
        case VoxelType::UInt32:
            decode_as<std::uint32_t>(in, count, swap, out);
            break;
        case VoxelType::Int32:
            decode_as<std::int32_t>(in, count, swap, out);
            break;
        case VoxelType::Float32:
            decode_as<float>(in, count, swap, out);
            break;
        case VoxelType::Float64:
            decode_as<double>(in, count, swap, out);
            break;
    }
}

}  // namespace fovea::models::volume::detail
