#pragma once
// Deflate (zlib stream) decompression through zlib, for BLF log containers and MDF4 DZ
// blocks. A stream cut off part way gives what it holds so far, so a truncated file
// reads up to the cut.

#include <cstdint>
#include <span>
#include <vector>

namespace fovea::adapters::can::detail {

struct InflateResult {
    std::size_t bytes = 0;        // written to the front of `out`
    bool complete = false;        // the stream ended (Z_STREAM_END) and filled `out` exactly
    const char* error = nullptr;  // zlib's reason when the data is not a valid stream
    // The stream inflated to its end, but its Adler-32 check (RFC 1950 section 2.2) does
    // not match what came out: some of those bytes are wrong, and nothing says which.
    bool checksum_failed = false;
};

// Inflates the zlib stream `in` into `out` (sized to the expected length, which bounds
// what is written).
InflateResult inflate_zlib(std::span<const std::uint8_t> in, std::span<std::uint8_t> out);

// Deflates `in` as one zlib stream at `level` (0..9, -1: zlib's default) into `out`
// (replacing its content); false when zlib fails.
bool deflate_zlib(std::span<const std::uint8_t> in, int level, std::vector<std::uint8_t>& out);

}  // namespace fovea::adapters::can::detail
