#include "adapters/can/detail/inflate.h"

#include <zlib.h>

#include <cstring>
#include <limits>

namespace fovea::adapters::can::detail {

InflateResult inflate_zlib(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) {
    InflateResult result;
    if (in.size() > std::numeric_limits<uInt>::max() ||
        out.size() > std::numeric_limits<uInt>::max()) {
        result.error = "block too large for zlib";
        return result;
    }
    z_stream z{};
    if (inflateInit(&z) != Z_OK) {
        result.error = "zlib could not start";
        return result;
    }
    z.next_in = const_cast<Bytef*>(in.data());
    z.avail_in = static_cast<uInt>(in.size());
    z.next_out = out.data();
    z.avail_out = static_cast<uInt>(out.size());
    const int rc = inflate(&z, Z_SYNC_FLUSH);
    result.bytes = out.size() - z.avail_out;
    if (rc == Z_STREAM_END)
        result.complete = z.avail_out == 0;
    else if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT || rc == Z_MEM_ERROR || rc == Z_STREAM_ERROR)
        result.error = z.msg ? z.msg : "invalid deflate data";
    // zlib says a failed check only in its message (inflate.c, state CHECK).
    result.checksum_failed =
        rc == Z_DATA_ERROR && z.msg && std::strcmp(z.msg, "incorrect data check") == 0;
    inflateEnd(&z);
    return result;
}

bool deflate_zlib(std::span<const std::uint8_t> in, int level, std::vector<std::uint8_t>& out) {
    uLongf size = compressBound(static_cast<uLong>(in.size()));
    out.resize(size);
    if (compress2(out.data(), &size, in.data(), static_cast<uLong>(in.size()), level) != Z_OK)
        return false;
    out.resize(size);
    return true;
}

}  // namespace fovea::adapters::can::detail
