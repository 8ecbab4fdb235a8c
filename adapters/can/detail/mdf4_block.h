#pragma once
// One MDF 4 block read whole (ASAM MDF 4.1 section 5.2): the 24-byte header ("##" and a
// two-letter id, length, link count), its links and its data section, checked against
// the file's size. Used for the small blocks of the structure (HD, DG, CG, CN, CC, TX,
// DL, HL); data blocks (DT, SD, DZ) are streamed by mdf4_stream.h.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "adapters/can/detail/byte_source.h"
#include "models/diagnostic.h"
#include "models/expected.h"

namespace fovea::adapters::can::detail::mdf4 {

inline constexpr std::uint64_t kBlockHeaderSize = 24;
// The largest structure block read whole (a DL list of a few hundred thousand links).
inline constexpr std::uint64_t kMaxBlockRead = 64u << 20;

struct Block {
    std::uint64_t offset = 0;
    char id[2] = {};  // "DG" for "##DG"
    std::uint64_t length = 0;
    std::vector<std::uint64_t> links;
    std::vector<std::uint8_t> data;

    bool is(std::string_view two_letters) const {
        return id[0] == two_letters[0] && id[1] == two_letters[1];
    }
    std::uint64_t link(std::size_t i) const { return i < links.size() ? links[i] : 0; }
    // A field of the data section, 0 when the section is too short for it.
    template <class T>
    T get(std::size_t at) const;
};

// Reads the block at `offset`; an error (at that offset) when it is not a block, is cut
// off by the end of the file, or is larger than `max_data` bytes of data. `expected`
// ("DG", or "" for any) names the block the link should reach.
models::Expected<Block> read_block(ByteSource& bytes, const std::string& file, std::uint64_t offset,
                                   std::string_view expected, std::size_t max_data = 1 << 20);
// Only the two-letter id of the block at `offset` ("" when there is none).
std::string block_id(ByteSource& bytes, std::uint64_t offset);
// The text of a TX block (or MD block, XML as it is), up to its first NUL; "" for link 0.
std::string read_text(ByteSource& bytes, const std::string& file, std::uint64_t link);

models::Diagnostic error_at(const std::string& file, std::uint64_t offset, std::string message);

}  // namespace fovea::adapters::can::detail::mdf4
