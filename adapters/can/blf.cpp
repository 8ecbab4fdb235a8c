#include "adapters/can/blf.h"

#include <algorithm>
#include <cstring>

#include <fmt/format.h>

#include "adapters/can/detail/blf_format.h"
#include "adapters/can/detail/civil_time.h"
#include "adapters/can/detail/inflate.h"
#include "adapters/can/detail/le_bytes.h"
#include "adapters/can/detail/text.h"

namespace fovea::adapters::can {

namespace blf = detail::blf;
using detail::load_u16;
using detail::load_u32;
using detail::load_u64;

namespace {

// Larger than any container a logger writes (Vector and python-can: 128 KiB of objects),
// small enough that a corrupt size field cannot exhaust memory.
constexpr std::uint32_t kMaxContainerBytes = 64u << 20;
constexpr std::uint32_t kMaxObjectBytes = 16u << 20;

bool is_signature(const std::uint8_t* p) {
    return std::memcmp(p, "LOBJ", 4) == 0;
}

// SYSTEMTIME (year, month, day of week, day, hour, minute, second, milliseconds) as ns
// since the epoch, read as UTC; 0 when it is not a valid date (python-can does the same)
// or lies outside 1970..2200 (ns since the epoch in 64 bits end in 2262).
std::int64_t systemtime_ns(const std::uint8_t* p) {
    std::uint16_t v[8];
    for (int i = 0; i < 8; ++i) v[i] = load_u16(p + 2 * i);
    const unsigned year = v[0], month = v[1], day = v[3];
    if (year < 1970 || year > 2200 || month < 1 || month > 12 || day < 1 ||
        day > detail::days_in_month(year, month) || v[4] > 23 || v[5] > 59 || v[6] > 59 ||
        v[7] > 999)
        return 0;
    const std::int64_t days = detail::days_from_civil(year, month, day);
    return ((days * 24 + v[4]) * 60 + v[5]) * 60'000'000'000LL + v[6] * 1'000'000'000LL +
           v[7] * 1'000'000LL;
}

}  // namespace

BlfReader::BlfReader(std::unique_ptr<detail::ByteSource> bytes, std::string file)
    : LogReader(std::move(file), LogFormat::Blf), bytes_(std::move(bytes)) {
    read_file_header();
}

void BlfReader::problem(std::uint64_t offset, std::string_view message) {
    ++stats_.records;
    malformed_at(offset, message);
}

void BlfReader::read_file_header() {
    std::uint8_t header[blf::kFileHeaderSize] = {};
    const std::size_t got = bytes_->read_at(0, header);
    if (got < 4 || std::memcmp(header, "LOGG", 4) != 0) {
        problem(0, "not a BLF file: it does not start with the signature 'LOGG'");
        ended_ = true;
        return;
    }
    const std::uint32_t header_size = got >= 8 ? load_u32(header + 4) : 0;
    if (got < blf::kStopTimeAt || header_size < blf::kStopTimeAt) {
        problem(0, fmt::format("the BLF file header is cut off ({} bytes, expected {})", got,
                               blf::kFileHeaderSize));
        ended_ = true;
        return;
    }
    if (header_size > bytes_->size()) {
        problem(4, fmt::format("the BLF file header says it is {} bytes long, more than the "
                               "file ({} bytes)",
                               header_size, bytes_->size()));
        ended_ = true;
        return;
    }
    start_ns_ = systemtime_ns(header + blf::kStartTimeAt);
    next_object_ = header_size;
}

std::uint64_t BlfReader::object_offset(std::size_t at) const {
    return at < tail_size_ ? previous_container_at_ : container_at_;
}

// Reads top-level objects up to the next LOG_CONTAINER and appends its objects to
// inner_; objects outside containers are counted as skipped. False at the end.
bool BlfReader::load_next_container() {
    const std::uint64_t size = bytes_->size();
    while (next_object_ < size) {
        std::uint8_t base[blf::kBaseHeaderSize + blf::kContainerHeaderSize];
        const std::size_t got = bytes_->read_at(next_object_, base);
        if (got < blf::kBaseHeaderSize) {
            if (std::any_of(base, base + got, [](std::uint8_t b) { return b != 0; }))
                problem(next_object_, "the file ends inside an object header");
            return false;
        }
        if (!is_signature(base)) {
            problem(next_object_,
                    "expected an object (signature 'LOBJ') here; the file is "
                    "read again from the next object found");
            // Resynchronise on the next signature in the file. A buffer on the stack, not
            // a fresh zero-filled vector per resync: a damaged file can need thousands
            // (a quarter of make fuzz's blf time went to their memset).
            std::uint8_t chunk[4096];
            std::uint64_t from = next_object_ + 1;
            bool found = false;
            while (!found && from < size) {
                const std::size_t n = bytes_->read_at(from, chunk);
                if (n < 4) break;
                for (std::size_t i = 0; i + 4 <= n; ++i)
                    if (is_signature(&chunk[i])) {
                        from += i;
                        found = true;
                        break;
                    }
                if (!found) from += n - 3;
            }
            if (!found) return false;
            next_object_ = from;
            continue;
        }
        const std::uint32_t object_size = load_u32(base + 8);
        const std::uint32_t type = load_u32(base + 12);
        if (object_size < blf::kBaseHeaderSize) {
            problem(next_object_,
                    fmt::format("object size {} is smaller than its header", object_size));
            next_object_ += 4;
            continue;
        }
        const std::uint64_t at = next_object_;
        // Padding: BLF pads by size % 4 (in 64 bits: a size near 2^32 must not wrap to 0).
        next_object_ += std::uint64_t{object_size} + object_size % 4;
        if (type != blf::kLogContainer) {
            ++stats_.records;
            ++stats_.skipped;
            continue;
        }
        if (got < sizeof base || object_size < sizeof base) {
            problem(at, "the log container is too short for its header");
            continue;
        }
        const std::uint16_t method = load_u16(base + blf::kBaseHeaderSize);
        const std::uint32_t uncompressed = load_u32(base + blf::kBaseHeaderSize + 8);
        const std::uint32_t stored = object_size - static_cast<std::uint32_t>(sizeof base);
        if (uncompressed > kMaxContainerBytes || stored > kMaxContainerBytes) {
            problem(at, fmt::format("log container of {} bytes ({} uncompressed) is larger "
                                    "than any BLF writer makes; skipped",
                                    stored, uncompressed));
            continue;
        }
        if (method != blf::kStored && method != blf::kZlib) {
            problem(at, fmt::format("unknown container compression method {} (0: stored, 2: "
                                    "zlib); skipped",
                                    method));
            continue;
        }
        // Never more than the file still holds, nor more than deflate can expand that to
        // (1032:1, RFC 1951's longest match per 2-bit code): a damaged size field must not
        // cost a 64 MiB fill per container (make fuzz spent 122 s in one).
        const std::uint64_t left = size > at + sizeof base ? size - (at + sizeof base) : 0;
        compressed_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(stored, left)));
        const std::size_t read = bytes_->read_at(at + sizeof base, compressed_);
        // Keep what is left of the previous container's objects in front, unless its data
        // broke off: then that stub is dropped and counted, not glued to this container's
        // first object (soak part b found a damaged container costing the next one a frame).
        if (cut_short_) {
            const std::size_t stub = inner_.size() - inner_pos_;
            if (std::any_of(inner_.begin() + static_cast<std::ptrdiff_t>(inner_pos_), inner_.end(),
                            [](std::uint8_t b) { return b != 0; }))
                problem(object_offset(inner_pos_),
                        fmt::format("an object cut off where the container's data broke off "
                                    "({} of its bytes are there); dropped",
                                    stub));
            inner_pos_ = inner_.size();
            cut_short_ = false;
        }
        inner_.erase(inner_.begin(), inner_.begin() + static_cast<std::ptrdiff_t>(inner_pos_));
        inner_pos_ = 0;
        tail_size_ = inner_.size();
        previous_container_at_ = container_at_;
        container_at_ = at;
        const std::size_t old = inner_.size();
        if (method == blf::kStored) {
            inner_.insert(inner_.end(), compressed_.begin(),
                          compressed_.begin() + static_cast<std::ptrdiff_t>(read));
        } else {
            const std::size_t room = static_cast<std::size_t>(
                std::min<std::uint64_t>(uncompressed, std::uint64_t{read} * 1032 + 64));
            inner_.resize(old + room);
            const auto result = detail::inflate_zlib(std::span(compressed_.data(), read),
                                                     std::span(inner_.data() + old, room));
            inner_.resize(old + result.bytes);
            cut_short_ = result.error || (read == stored && result.bytes < uncompressed);
            if (result.checksum_failed)
                drop_container_objects(at, old);
            else if (result.error)
                problem(at, fmt::format("the container's zlib data is corrupt ({}) after {} of "
                                        "{} bytes; the objects before are read",
                                        result.error, result.bytes, uncompressed));
            else if (read == stored && result.bytes < uncompressed)
                problem(at, fmt::format("the container holds {} of the {} bytes its header "
                                        "says; the objects before are read",
                                        result.bytes, uncompressed));
        }
        if (read < stored) {
            problem(at, fmt::format("the file ends inside this log container ({} of {} bytes): "
                                    "the objects before the cut are read",
                                    read, stored));
            next_object_ = size;
        }
        return true;
    }
    return false;
}

// A container whose zlib check fails inflated to bytes of which some are wrong, and
// nothing says which: an object read from them could be a frame that never was on the
// bus. So all of the container's objects (from `from` in inner_) are dropped, each
// counted as a malformed record, and the container is reported at its offset; an object
// begun in the container before is left a stub (cut_short_), dropped with the next load.
void BlfReader::drop_container_objects(std::uint64_t at, std::size_t from) {
    std::size_t objects = 0;
    for (std::size_t i = from; i + blf::kBaseHeaderSize <= inner_.size();) {
        if (!is_signature(&inner_[i])) {
            ++i;
            continue;
        }
        ++objects;
        const std::uint32_t size = load_u32(&inner_[i + 8]);
        i += std::max<std::size_t>(size, blf::kBaseHeaderSize);
    }
    inner_.resize(from);
    problem(at, fmt::format("the container's zlib checksum fails (its data is damaged): its {} "
                            "objects are dropped and counted as malformed",
                            objects));
    stats_.records += objects;
    stats_.malformed += objects;
}

// Where the next object of inner_ starts (after up to 7 padding bytes, as python-can
// looks for it), if it is complete.
BlfReader::Next BlfReader::find_object(std::size_t& at) {
    const std::size_t end = inner_.size();
    const std::size_t window = std::min(inner_pos_ + 8, end >= 3 ? end - 3 : 0);
    for (std::size_t i = inner_pos_; i < window; ++i) {
        if (!is_signature(&inner_[i])) continue;
        if (i + blf::kBaseHeaderSize > end) return Next::NeedMore;
        const std::uint32_t size = load_u32(&inner_[i + 8]);
        if (size < blf::kBaseHeaderSize || size > kMaxObjectBytes) {
            at = i;
            return Next::Garbage;
        }
        if (i + size > end) return Next::NeedMore;
        at = i;
        return Next::Object;
    }
    if (inner_pos_ + 8 + 4 > end) return Next::NeedMore;
    at = inner_pos_;
    return Next::Garbage;
}

void BlfReader::finish() {
    const std::size_t left = inner_.size() - inner_pos_;
    const bool padding = std::all_of(inner_.begin() + static_cast<std::ptrdiff_t>(inner_pos_),
                                     inner_.end(), [](std::uint8_t b) { return b == 0; });
    if (left > 0 && !padding)
        problem(object_offset(inner_pos_),
                fmt::format("the file ends inside an object ({} bytes of it are there)", left));
    inner_.clear();
    inner_pos_ = tail_size_ = 0;
    ended_ = true;
}

// Past the objects that began in the container before (inner_ holds that tail first), a
// place in the current container's objects is a place in the file: the container
// inflates to the same bytes whenever it is read.
std::optional<ResumePoint> BlfReader::resume_point() const {
    if (ended_ || container_at_ == 0 || inner_pos_ < tail_size_) return std::nullopt;
    return ResumePoint{.offset = container_at_, .inner = inner_pos_ - tail_size_};
}

models::Expected<void> BlfReader::resume_at(ResumePoint point) {
    if (stats_.records != 0 || container_at_ != 0)
        return models::unexpected(cannot_resume("the reader has read objects"));
    if (point == ResumePoint{}) return {};
    next_object_ = point.offset;
    if (!load_next_container() || container_at_ != point.offset || point.inner > inner_.size())
        return models::unexpected(cannot_resume(fmt::format(
            "no log container with {} bytes of objects at byte {}", point.inner, point.offset)));
    inner_pos_ = static_cast<std::size_t>(point.inner);
    stats_ = {};
    diagnostics_ = {};
    return {};
}

std::size_t BlfReader::read(std::span<CanFrame> out, std::span<std::uint64_t> positions) {
    std::size_t n = 0;
    while (n < out.size() && !ended_) {
        std::size_t at = 0;
        const Next next = find_object(at);
        if (next == Next::NeedMore) {
            if (!load_next_container()) finish();
            continue;
        }
        if (next == Next::Garbage) {
            problem(object_offset(at),
                    "expected an object (signature 'LOBJ') inside the log "
                    "container; skipped to the next one");
            std::size_t i = at + 1;
            while (i + 4 <= inner_.size() && !is_signature(&inner_[i])) ++i;
            inner_pos_ = std::min(i, inner_.size() >= 3 ? inner_.size() - 3 : inner_.size());
            continue;
        }
        const std::uint32_t size = load_u32(&inner_[at + 8]);
        ++stats_.records;
        CanFrame& f = out[n];
        switch (parse_object(&inner_[at], size, f)) {
            case Parsed::Frame:
                if (!positions.empty()) positions[n] = object_offset(at);
                ++n;
                break;
            case Parsed::Skip:
                ++stats_.skipped;
                break;
            case Parsed::Malformed:
                malformed_at(object_offset(at), error_message_);
                break;
        }
        inner_pos_ = at + size;
    }
    stats_.frames += n;
    stats_.bytes = bytes_->bytes_read();
    return n;
}

BlfReader::Parsed BlfReader::reject(const char* message) {
    error_message_ = message;
    return Parsed::Malformed;
}

bool BlfReader::set_channel(std::uint32_t channel, CanFrame& f) {
    const int bus = numbered_bus(channel);
    if (bus < 0) return false;
    f.bus = static_cast<std::uint16_t>(bus);
    return true;
}

BlfReader::Parsed BlfReader::parse_object(const std::uint8_t* object, std::uint32_t size,
                                          CanFrame& f) {
    const std::uint32_t header_size = load_u16(object + 4);
    const std::uint16_t version = load_u16(object + 6);
    const std::uint32_t type = load_u32(object + 12);
    if (type != blf::kCanMessage && type != blf::kCanMessage2 && type != blf::kCanFdMessage &&
        type != blf::kCanFdMessage64 && type != blf::kCanErrorExt)
        return Parsed::Skip;
    if (version != 1 && version != 2) return reject("unknown object header version (1 or 2)");
    if (header_size < (version == 1 ? blf::kHeaderV1Size : blf::kHeaderV2Size) ||
        header_size > size)
        return reject("the object header size does not fit the object");
    const std::uint32_t flags = load_u32(object + blf::kBaseHeaderSize);
    const std::uint64_t stamp = load_u64(object + blf::kBaseHeaderSize + 8);
    // 10 us or 1 ns units; unsigned arithmetic, so a corrupt stamp wraps instead of
    // overflowing.
    const std::uint64_t offset_ns = flags == blf::kTimeTenMicros ? stamp * 10'000u : stamp;
    f.t_ns = static_cast<std::int64_t>(static_cast<std::uint64_t>(start_ns_) + offset_ns);
    f.id = 0;
    f.len = 0;
    f.flags = 0;
    f.bus = 0;
    std::memset(f.data.data(), 0, f.data.size());
    const std::uint8_t* body = object + header_size;
    const std::uint32_t body_size = size - header_size;
    switch (type) {
        case blf::kCanFdMessage:
            return parse_fd(body, body_size, f);
        case blf::kCanFdMessage64:
            return parse_fd64(body, body_size, f);
        case blf::kCanErrorExt:
            if (body_size < blf::kCanErrorExtSize) return reject("CAN_ERROR_EXT object too short");
            f.flags = CanFrame::kError;
            return set_channel(load_u16(body), f) ? Parsed::Frame
                                                  : reject("too many channels (at most 256)");
        default:
            return parse_classic(body, body_size, f);
    }
}

namespace {
bool set_id(std::uint32_t raw, CanFrame& f) {
    const bool extended = raw & blf::kExtendedId;
    f.id = raw & 0x1FFFFFFFu;
    if (extended) f.flags |= CanFrame::kExtended;
    return extended || f.id <= 0x7FFu;
}
}  // namespace

BlfReader::Parsed BlfReader::parse_classic(const std::uint8_t* body, std::uint32_t size,
                                           CanFrame& f) {
    if (size < blf::kCanMessageSize) return reject("CAN_MESSAGE object too short");
    const std::uint8_t flags = body[2];
    const std::uint8_t dlc = body[3];
    if (!set_id(load_u32(body + 4), f))
        return reject("a standard (11-bit) identifier is at most 7FF");
    // DLC 9..15 on classic CAN still means 8 bytes (ISO 11898-1).
    f.len = dlc > 8 ? 8 : dlc;
    if (flags & blf::kMessageRemote)
        f.flags |= CanFrame::kRemote;
    else
        std::memcpy(f.data.data(), body + 8, f.len);
    return set_channel(load_u16(body), f) ? Parsed::Frame
                                          : reject("too many channels (at most 256)");
}

BlfReader::Parsed BlfReader::parse_fd(const std::uint8_t* body, std::uint32_t size, CanFrame& f) {
    if (size < blf::kCanFdMessageSize) return reject("CAN_FD_MESSAGE object too short");
    const std::uint8_t flags = body[2];
    const std::uint8_t fd_flags = body[13];
    const std::uint8_t valid = body[14];
    if (!set_id(load_u32(body + 4), f))
        return reject("a standard (11-bit) identifier is at most 7FF");
    if (fd_flags & blf::kFdEdl) {
        f.flags |= CanFrame::kFd;
        if (fd_flags & blf::kFdBrs) f.flags |= CanFrame::kBrs;
        if (fd_flags & blf::kFdEsi) f.flags |= CanFrame::kEsi;
        f.len = valid > 64 ? 64 : valid;
    } else {
        f.len = valid > 8 ? 8 : valid;
        if (flags & blf::kMessageRemote) {
            f.flags |= CanFrame::kRemote;
            f.len = std::min<std::uint8_t>(body[3], 8);
        }
    }
    if (!f.remote()) std::memcpy(f.data.data(), body + 20, f.len);
    return set_channel(load_u16(body), f) ? Parsed::Frame
                                          : reject("too many channels (at most 256)");
}

BlfReader::Parsed BlfReader::parse_fd64(const std::uint8_t* body, std::uint32_t size, CanFrame& f) {
    if (size < blf::kCanFdMessage64Size) return reject("CAN_FD_MESSAGE_64 object too short");
    const std::uint8_t dlc = body[1];
    const std::uint8_t valid = body[2];
    const std::uint32_t flags = load_u32(body + 12);
    if (!set_id(load_u32(body + 4), f))
        return reject("a standard (11-bit) identifier is at most 7FF");
    // The data follows the fixed part and ends with the object.
    const std::uint32_t available = size - blf::kCanFdMessage64Size;
    std::uint32_t bytes = std::min<std::uint32_t>(valid, 64);
    if (bytes > available) {
        if (!warned_short_fd64_) {
            warning_at(container_at_, fmt::format("a CAN_FD_MESSAGE_64 object holds {} of the {} "
                                                  "data bytes it announces; its frame (and any "
                                                  "other like it) keeps the bytes it holds",
                                                  available, valid));
            warned_short_fd64_ = true;
        }
        bytes = available;
    }
    if (flags & blf::kFd64Edl) {
        // ISO 11898-1:2015 has no remote frames in FD format: the RTR bit is ignored.
        f.flags |= CanFrame::kFd;
        if (flags & blf::kFd64Brs) f.flags |= CanFrame::kBrs;
        if (flags & blf::kFd64Esi) f.flags |= CanFrame::kEsi;
        f.len = static_cast<std::uint8_t>(bytes);
        std::memcpy(f.data.data(), body + blf::kCanFdMessage64Size, f.len);
    } else if (flags & blf::kFd64Remote) {
        f.flags |= CanFrame::kRemote;
        f.len = dlc > 8 ? 8 : dlc;
    } else {
        f.len = static_cast<std::uint8_t>(std::min<std::uint32_t>(bytes, 8));
        std::memcpy(f.data.data(), body + blf::kCanFdMessage64Size, f.len);
    }
    return set_channel(body[0], f) ? Parsed::Frame : reject("too many channels (at most 256)");
}

}  // namespace fovea::adapters::can
