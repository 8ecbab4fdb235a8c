#include "adapters/can/detail/mdf4_block.h"

#include <algorithm>
#include <cstring>

#include <fmt/format.h>

#include "adapters/can/detail/le_bytes.h"

namespace fovea::adapters::can::detail::mdf4 {

template <class T>
T Block::get(std::size_t at) const {
    if (at + sizeof(T) > data.size()) return T{};
    return load_le<T>(data.data() + at);
}
template std::uint8_t Block::get<std::uint8_t>(std::size_t) const;
template std::uint16_t Block::get<std::uint16_t>(std::size_t) const;
template std::uint32_t Block::get<std::uint32_t>(std::size_t) const;
template std::uint64_t Block::get<std::uint64_t>(std::size_t) const;
template double Block::get<double>(std::size_t) const;

models::Diagnostic error_at(const std::string& file, std::uint64_t offset, std::string message) {
    models::Diagnostic d{models::Diagnostic::Level::Error, file, 0, 0, std::move(message)};
    d.offset = static_cast<std::int64_t>(offset);
    return d;
}

std::string block_id(ByteSource& bytes, std::uint64_t offset) {
    std::uint8_t head[4];
    if (offset == 0 || bytes.read_at(offset, head) != 4 || head[0] != '#' || head[1] != '#')
        return {};
    return std::string(reinterpret_cast<const char*>(head + 2), 2);
}

models::Expected<Block> read_block(ByteSource& bytes, const std::string& file, std::uint64_t offset,
                                   std::string_view expected, std::size_t max_data) {
    std::uint8_t head[kBlockHeaderSize];
    // A target past the end is located at the end of the file, where reading stopped.
    if (offset >= bytes.size() || bytes.read_at(offset, head) != kBlockHeaderSize)
        return models::unexpected(error_at(
            file, std::min(offset, bytes.size()),
            fmt::format("a link points to {}, past the end of the file ({} bytes; cut off?)",
                        offset, bytes.size())));
    if (offset % 8 != 0 || offset < 64)
        return models::unexpected(
            error_at(file, offset,
                     fmt::format("a link points to {} (blocks start at multiples of 8 "
                                 "after the ID block)",
                                 offset)));
    if (head[0] != '#' || head[1] != '#')
        return models::unexpected(error_at(file, offset, "a link points to no block ('##..')"));
    Block b;
    b.offset = offset;
    b.id[0] = static_cast<char>(head[2]);
    b.id[1] = static_cast<char>(head[3]);
    if (!expected.empty() && !b.is(expected))
        return models::unexpected(error_at(
            file, offset,
            fmt::format("expected a ##{} block, found ##{}{}", expected, b.id[0], b.id[1])));
    b.length = load_u64(head + 8);
    const std::uint64_t link_count = load_u64(head + 16);
    if (b.length < kBlockHeaderSize || link_count > (b.length - kBlockHeaderSize) / 8)
        return models::unexpected(
            error_at(file, offset,
                     fmt::format("the ##{}{} block's length {} cannot hold its {} links", b.id[0],
                                 b.id[1], b.length, link_count)));
    const std::uint64_t data_size = b.length - kBlockHeaderSize - 8 * link_count;
    if (data_size > max_data || b.length > kMaxBlockRead)
        return models::unexpected(
            error_at(file, offset,
                     fmt::format("the ##{}{} block is {} bytes, more than such a block "
                                 "can need",
                                 b.id[0], b.id[1], b.length)));
    if (offset + b.length > bytes.size())
        return models::unexpected(
            error_at(file, offset,
                     fmt::format("the ##{}{} block of {} bytes is cut off by the end of "
                                 "the file",
                                 b.id[0], b.id[1], b.length)));
    std::vector<std::uint8_t> rest(b.length - kBlockHeaderSize);
    if (bytes.read_at(offset + kBlockHeaderSize, rest) != rest.size())
        return models::unexpected(error_at(file, offset, "reading the block failed"));
    b.links.resize(link_count);
    for (std::uint64_t i = 0; i < link_count; ++i) b.links[i] = load_u64(rest.data() + 8 * i);
    b.data.assign(rest.begin() + static_cast<std::ptrdiff_t>(8 * link_count), rest.end());
    return b;
}

std::string read_text(ByteSource& bytes, const std::string& file, std::uint64_t link) {
    if (link == 0) return {};
    auto block = read_block(bytes, file, link, "", 1 << 16);
    if (!block || !(block->is("TX") || block->is("MD"))) return {};
    const auto& d = block->data;
    // A block of no data (found by mdf4_fuzz): memchr must not get its null data().
    if (d.empty()) return {};
    const auto* end = static_cast<const std::uint8_t*>(std::memchr(d.data(), 0, d.size()));
    return std::string(d.begin(), end ? d.begin() + (end - d.data()) : d.end());
}

}  // namespace fovea::adapters::can::detail::mdf4
