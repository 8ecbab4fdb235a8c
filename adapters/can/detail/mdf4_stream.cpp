#include "adapters/can/detail/mdf4_stream.h"

#include <algorithm>
#include <cstring>
#include <unordered_set>

#include <fmt/format.h>

#include "adapters/can/detail/inflate.h"
#include "adapters/can/detail/le_bytes.h"
#include "adapters/can/detail/mdf4_block.h"

namespace fovea::adapters::can::detail::mdf4 {

namespace {
constexpr std::size_t kWindow = 1 << 20;
// DZ blocks hold at most a few MiB (writers split at 4 MiB); this bounds a corrupt one.
constexpr std::uint64_t kMaxDeflatedBlock = 256u << 20;
constexpr std::size_t kMaxFragments = 10'000'000;
}  // namespace

models::Expected<DataStream> DataStream::open(ByteSource& bytes, const std::string& file,
                                              std::uint64_t link, std::string_view kind,
                                              bool to_end_of_file) {
    DataStream s(bytes, file);
    if (link != 0)
        if (auto ok = s.add(link, kind, 0); !ok) return models::unexpected(std::move(ok.error()));
    if (to_end_of_file && !s.fragments_.empty()) {
        // Only the last block in stream order can grow without moving the others.
        Fragment& last = s.fragments_.back();
        if (!last.deflated && last.block == s.last_block() && last.data <= bytes.size())
            last.stored = last.size = bytes.size() - last.data;
    }
    for (auto& f : s.fragments_) {
        f.begin = s.size_;
        s.size_ += f.size;
    }
    return s;
}

models::Expected<void> DataStream::add_data_block(std::uint64_t link, std::string_view kind) {
    std::uint8_t head[kBlockHeaderSize];
    if (bytes_->read_at(link, head) != sizeof head || head[0] != '#' || head[1] != '#')
        return models::unexpected(error_at(file_, link, "a data link points to no block"));
    if (head[2] != kind[0] || head[3] != kind[1])
        return models::unexpected(
            error_at(file_, link,
                     fmt::format("expected a ##{} block, found ##{}{}", kind,
                                 static_cast<char>(head[2]), static_cast<char>(head[3]))));
    const std::uint64_t length = load_u64(head + 8);
    if (length < kBlockHeaderSize)
        return models::unexpected(
            error_at(file_, link, "the data block is shorter than its header"));
    Fragment f;
    f.block = link;
    f.data = link + kBlockHeaderSize;
    f.stored = f.size = length - kBlockHeaderSize;
    // Compared without adding, which wraps for a length near 2^64 (found by mdf4_fuzz:
    // the block then seemed whole, a stream of 2^64 bytes, and a VLSD search seeking
    // through it record by record never ended).
    if (f.data > bytes_->size() || f.stored > bytes_->size() - f.data) {
        const std::uint64_t there = bytes_->size() > f.data ? bytes_->size() - f.data : 0;
        if (!problem_)
            problem_ = error_at(file_, link,
                                fmt::format("the ##{} block holds {} bytes but the file ends "
                                            "after {} of them (cut off)",
                                            kind, f.stored, there));
        f.stored = f.size = there;
    }
    fragments_.push_back(f);
    return {};
}

// A DL list holds DT (SD) and DZ blocks only (section 5.21). One whose block id is
// damaged but whose header is whole costs its own bytes, not the list: it becomes a gap
// of the length its header gives, and the blocks after it are read.
models::Expected<void> DataStream::add_list_member(std::uint64_t link, std::string_view kind) {
    if (link >= bytes_->size()) return add(link, kind, 2);  // says the file is cut off
    const std::string id = block_id(*bytes_, link);
    if (id == kind || id == "DZ") return add(link, kind, 2);
    const std::string found = id.empty() ? "no block" : "##" + id;
    std::uint8_t head[kBlockHeaderSize];
    const bool whole_header =
        bytes_->read_at(link, head) == sizeof head && head[0] == '#' && head[1] == '#';
    const std::uint64_t length = whole_header ? load_u64(head + 8) : 0;
    const std::string expected = fmt::format(
        "expected a ##{} or ##DZ block of the data list at offset {}, found {}", kind, link, found);
    if (fragments_.size() >= kMaxFragments || length < kBlockHeaderSize ||
        length > bytes_->size() - link)
        return models::unexpected(error_at(file_, link, expected));
    Fragment f;
    f.block = link;
    f.data = link + kBlockHeaderSize;
    f.stored = f.size = length - kBlockHeaderSize;
    f.lost = fmt::format("{}: its {} bytes of data are lost", expected, f.size);
    fragments_.push_back(std::move(f));
    return {};
}

models::Expected<void> DataStream::add(std::uint64_t link, std::string_view kind, int depth) {
    if (fragments_.size() >= kMaxFragments)
        return models::unexpected(error_at(file_, link, "too many data blocks"));
    // A target past the end is located at the end of the file, where reading stopped.
    if (link >= bytes_->size())
        return models::unexpected(error_at(
            file_, bytes_->size(),
            fmt::format("a data link points to {}, past the end of the file ({} bytes; cut "
                        "off?)",
                        link, bytes_->size())));
    const std::string id = block_id(*bytes_, link);
    if (id == kind) return add_data_block(link, kind);
    if (id == "DZ") {
        std::uint8_t head[kBlockHeaderSize + 24];
        if (bytes_->read_at(link, head) != sizeof head)
            return models::unexpected(error_at(file_, link, "the DZ block is cut off"));
        const std::uint64_t length = load_u64(head + 8);
        const std::uint8_t zip_type = head[kBlockHeaderSize + 2];
        Fragment f;
        f.block = link;
        f.data = link + sizeof head;
        f.size = load_u64(head + kBlockHeaderSize + 8);
        f.stored = load_u64(head + kBlockHeaderSize + 16);
        f.deflated = true;
        f.columns = zip_type == 1 ? load_u32(head + kBlockHeaderSize + 4) : 0;
        if (head[kBlockHeaderSize] != kind[0] || head[kBlockHeaderSize + 1] != kind[1])
            return models::unexpected(
                error_at(file_, link,
                         fmt::format("the DZ block holds a ##{}{} block where ##{} belongs",
                                     static_cast<char>(head[kBlockHeaderSize]),
                                     static_cast<char>(head[kBlockHeaderSize + 1]), kind)));
        if (zip_type > 1)
            return models::unexpected(
                error_at(file_, link,
                         fmt::format("DZ zip type {} (0: deflate, 1: transposition + "
                                     "deflate)",
                                     zip_type)));
        if (f.size > kMaxDeflatedBlock || f.stored > kMaxDeflatedBlock ||
            length < sizeof head + f.stored)
            return models::unexpected(error_at(file_, link, "the DZ block's sizes do not fit"));
        fragments_.push_back(f);
        return {};
    }
    if (depth > 1)
        return models::unexpected(error_at(file_, link, "a data list inside a data list"));
    if (id == "HL") {
        auto hl = read_block(*bytes_, file_, link, "HL");
        if (!hl) return models::unexpected(std::move(hl.error()));
        return add(hl->link(0), kind, depth + 1);
    }
    if (id == "DL") {
        std::unordered_set<std::uint64_t> seen;
        for (std::uint64_t next = link; next != 0;) {
            if (!seen.insert(next).second)
                return models::unexpected(error_at(file_, next, "a link loop in the data list"));
            auto dl = read_block(*bytes_, file_, next, "DL", kMaxBlockRead);
            if (!dl) return models::unexpected(std::move(dl.error()));
            for (std::size_t i = 1; i < dl->links.size(); ++i)
                if (dl->links[i] != 0)
                    if (auto ok = add_list_member(dl->links[i], kind); !ok) return ok;
            next = dl->link(0);
        }
        return {};
    }
    return models::unexpected(
        error_at(file_, link,
                 fmt::format("a data link points to a ##{} block (##{}, ##DZ, ##DL or ##HL "
                             "expected)",
                             id.empty() ? "?" : id, kind)));
}

std::uint64_t DataStream::last_block() const {
    std::uint64_t last = 0;
    for (const auto& f : fragments_) last = std::max(last, f.block);
    return last;
}

std::uint64_t DataStream::file_offset() const {
    if (fragments_.empty()) return 0;
    auto it = std::upper_bound(fragments_.begin(), fragments_.end(), position_,
                               [](std::uint64_t p, const Fragment& f) { return p < f.begin; });
    const Fragment& f = *(it == fragments_.begin() ? it : it - 1);
    if (f.deflated) return f.block;
    return f.data + std::min(position_ - f.begin, f.stored);
}

void DataStream::end_at(std::uint64_t position, std::uint64_t offset, std::string message) {
    size_ = std::min(size_, position);
    if (!problem_) problem_ = error_at(file_, offset, std::move(message));
}

std::optional<models::Diagnostic> DataStream::take_problem() {
    if (problem_taken_ || !problem_) return std::nullopt;
    problem_taken_ = true;
    return problem_;
}

const DataStream::Fragment* DataStream::fragment_at(std::uint64_t position) const {
    auto it = std::upper_bound(fragments_.begin(), fragments_.end(), position,
                               [](std::uint64_t p, const Fragment& f) { return p < f.begin; });
    if (it == fragments_.begin()) return nullptr;
    return &*(it - 1);
}

std::optional<DataStream::Gap> DataStream::pass_gap() {
    if (position_ >= size_) return std::nullopt;
    const Fragment* f = fragment_at(position_);
    if (!f || f->lost.empty()) return std::nullopt;
    Gap gap{error_at(file_, f->block, f->lost), std::min(f->begin + f->size, size_)};
    position_ = gap.end;
    return gap;
}

bool DataStream::load_window() {
    const Fragment* found = fragment_at(position_);
    if (!found || !found->lost.empty()) return false;
    const std::size_t index = static_cast<std::size_t>(found - fragments_.data());
    Fragment& f = fragments_[index];
    window_fragment_ = index;
    if (!f.deflated) {
        const std::uint64_t within = position_ - f.begin;
        const std::size_t chunk = static_cast<std::size_t>(
            std::min<std::uint64_t>(kWindow, std::min(f.size, size_ - f.begin) - within));
        window_.resize(chunk);
        const std::size_t got = bytes_->read_at(f.data + within, window_);
        window_.resize(got);
        window_begin_ = position_;
        if (got < chunk)
            end_at(position_ + got, f.data + within + got, "reading the data failed here");
        return got > 0;
    }
    std::vector<std::uint8_t> deflated(f.stored);
    const std::size_t got = bytes_->read_at(f.data, deflated);
    std::vector<std::uint8_t> inflated(f.size);
    const auto result = inflate_zlib(std::span(deflated.data(), got), inflated);
    inflated.resize(result.bytes);
    if (result.checksum_failed) {
        // Inflated whole, but some bytes are wrong and nothing says which (RFC 1950
        // section 2.2): none of the block's records can be trusted, as a BLF container's.
        f.lost = fmt::format(
            "the DZ block's data inflates to {} bytes but fails its Adler-32 "
            "check: they are lost",
            result.bytes);
        window_.clear();
        return false;
    }
    if (f.columns > 0 && result.bytes < f.size) {
        // A transposed block is of no use in part: the stream ends before it.
        end_at(f.begin, f.block,
               fmt::format("the transposed DZ block's data breaks off after {} of its {} bytes",
                           result.bytes, f.size));
        window_.clear();
        return false;
    }
    if (result.bytes < f.size)
        end_at(f.begin + result.bytes, f.block,
               fmt::format("the DZ block's data breaks off after {} of its {} bytes ({})",
                           result.bytes, f.size,
                           result.error ? result.error
                                        : (got < f.stored ? "the file is cut off" : "too short")));
    if (f.columns > 0 && result.bytes == f.size) {
        // Transposition (section 5.26.2): the first rows * columns bytes were stored
        // column by column; the rest as they were.
        const std::uint64_t rows = f.size / f.columns;
        window_.resize(inflated.size());
        for (std::uint64_t c = 0; c < f.columns; ++c)
            for (std::uint64_t r = 0; r < rows; ++r)
                window_[r * f.columns + c] = inflated[c * rows + r];
        std::copy(inflated.begin() + static_cast<std::ptrdiff_t>(rows * f.columns), inflated.end(),
                  window_.begin() + static_cast<std::ptrdiff_t>(rows * f.columns));
    } else {
        window_ = std::move(inflated);
    }
    window_begin_ = f.begin;
    return position_ < window_begin_ + window_.size();
}

std::size_t DataStream::read(std::uint8_t* out, std::size_t n) {
    std::size_t done = 0;
    while (done < n && position_ < size_) {
        if (position_ < window_begin_ || position_ >= window_begin_ + window_.size()) {
            if (!load_window()) break;
            continue;
        }
        const std::uint64_t window_end =
            std::min<std::uint64_t>(window_begin_ + window_.size(), size_);
        const std::size_t k =
            static_cast<std::size_t>(std::min<std::uint64_t>(n - done, window_end - position_));
        std::memcpy(out + done, window_.data() + (position_ - window_begin_), k);
        done += k;
        position_ += k;
    }
    return done;
}

bool DataStream::seek(std::uint64_t position) {
    if (position > size_) return false;
    position_ = position;
    return true;
}

}  // namespace fovea::adapters::can::detail::mdf4
