#include "adapters/can/blf_writer.h"

#include <algorithm>
#include <cstring>

#include "adapters/can/detail/blf_format.h"
#include "adapters/can/detail/civil_time.h"
#include "adapters/can/detail/inflate.h"
#include "adapters/can/detail/le_bytes.h"

namespace fovea::adapters::can {

namespace blf = detail::blf;
using detail::store_le;

namespace {

// python-can's and Vector's container size: 128 KiB of objects before compression.
constexpr std::size_t kContainerBytes = 128 * 1024;
// The application python-can writes as (5: "CANoe/CANalyzer converter" in binlog's list).
constexpr std::uint8_t kApplicationId = 5;

// `t_ns` (ns since the epoch, UTC) as a SYSTEMTIME: year, month, day of week, day, hour,
// minute, second, milliseconds.
void store_systemtime(std::uint8_t* p, std::int64_t t_ns) {
    std::int64_t ms = t_ns / 1'000'000;
    if (t_ns % 1'000'000 < 0) --ms;
    std::int64_t days = ms / 86'400'000, in_day = ms % 86'400'000;
    if (in_day < 0) in_day += 86'400'000, --days;
    const auto date = detail::civil_from_days(days);
    const std::uint16_t v[8] = {static_cast<std::uint16_t>(date.year),
                                static_cast<std::uint16_t>(date.month),
                                static_cast<std::uint16_t>(((days % 7) + 11) % 7),  // 0: Sunday
                                static_cast<std::uint16_t>(date.day),
                                static_cast<std::uint16_t>(in_day / 3'600'000),
                                static_cast<std::uint16_t>(in_day / 60'000 % 60),
                                static_cast<std::uint16_t>(in_day / 1000 % 60),
                                static_cast<std::uint16_t>(in_day % 1000)};
    for (int i = 0; i < 8; ++i) store_le<std::uint16_t>(p + 2 * i, v[i]);
}

std::int64_t whole_milliseconds(std::int64_t t_ns) {
    std::int64_t ms = t_ns / 1'000'000;
    if (t_ns % 1'000'000 < 0) --ms;
    return ms * 1'000'000;
}

}  // namespace

BlfWriter::BlfWriter(std::FILE* file, std::optional<std::int64_t> start_ns)
    : file_(file), start_ns_(start_ns) {
    // The header is written now (so objects follow it) and again by finish().
    if (start_ns_) start_ns_ = whole_milliseconds(*start_ns_);
    ok_ = write_header();
    objects_.reserve(kContainerBytes);
}

BlfWriter::~BlfWriter() {
    if (file_) std::fclose(file_);
}

void BlfWriter::object(std::uint32_t type, std::uint64_t offset_ns, const std::uint8_t* body,
                       std::uint32_t size) {
    const std::uint32_t object_size = blf::kHeaderV1Size + size;
    std::uint8_t header[blf::kHeaderV1Size] = {};
    std::memcpy(header, "LOBJ", 4);
    store_le<std::uint16_t>(header + 4, blf::kHeaderV1Size);
    store_le<std::uint16_t>(header + 6, 1);  // header version 1
    store_le<std::uint32_t>(header + 8, object_size);
    store_le<std::uint32_t>(header + 12, type);
    store_le<std::uint32_t>(header + 16, blf::kTimeOneNanos);
    store_le<std::uint64_t>(header + 24, offset_ns);
    objects_.insert(objects_.end(), header, header + sizeof header);
    objects_.insert(objects_.end(), body, body + size);
    objects_.resize(objects_.size() + object_size % 4);  // BLF pads by size % 4
    ++object_count_;
}

bool BlfWriter::write(const CanFrame& f, std::string_view bus) {
    if (!start_ns_) start_ns_ = whole_milliseconds(f.t_ns) / 1'000'000'000 * 1'000'000'000;
    if (f.t_ns < *start_ns_ || !ok_) {
        ++failed_;
        return false;
    }
    last_ns_ = std::max(last_ns_, f.t_ns);
    const auto offset = static_cast<std::uint64_t>(f.t_ns - *start_ns_);
    const std::uint32_t ch = channel(bus);
    const std::uint32_t id = f.id | (f.extended() ? blf::kExtendedId : 0);
    std::uint8_t body[blf::kCanFdMessageSize] = {};
    store_le<std::uint16_t>(body, static_cast<std::uint16_t>(ch));
    if (f.error()) {
        // channel, length, flags, ecc, position, dlc, reserved, frame length, id, flags
        // ext, reserved, data: an error frame without details.
        object(blf::kCanErrorExt, offset, body, blf::kCanErrorExtSize);
    } else if (f.fd()) {
        const std::uint8_t len = std::min<std::uint8_t>(f.len, 64);
        static constexpr std::uint8_t kLengths[] = {12, 16, 20, 24, 32, 48, 64};
        std::uint8_t dlc = len;
        if (len > 8)
            dlc = static_cast<std::uint8_t>(
                9 + (std::lower_bound(kLengths, kLengths + 7, len) - kLengths));
        body[3] = dlc;
        store_le<std::uint32_t>(body + 4, id);
        body[13] = blf::kFdEdl | (f.flags & CanFrame::kBrs ? blf::kFdBrs : 0) |
                   (f.flags & CanFrame::kEsi ? blf::kFdEsi : 0);
        body[14] = len;
        std::memcpy(body + 20, f.data.data(), len);
        object(blf::kCanFdMessage, offset, body, blf::kCanFdMessageSize);
    } else {
        const std::uint8_t len = std::min<std::uint8_t>(f.len, 8);
        body[2] = f.remote() ? blf::kMessageRemote : 0;
        body[3] = len;
        store_le<std::uint32_t>(body + 4, id);
        if (!f.remote()) std::memcpy(body + 8, f.data.data(), len);
        object(blf::kCanMessage, offset, body, blf::kCanMessageSize);
    }
    ++written_;
    if (objects_.size() >= kContainerBytes) ok_ = write_container() && ok_;
    return ok_;
}

bool BlfWriter::write_container() {
    if (objects_.empty()) return true;
    if (!detail::deflate_zlib(objects_, 6, compressed_)) return false;
    const auto object_size = static_cast<std::uint32_t>(
        blf::kBaseHeaderSize + blf::kContainerHeaderSize + compressed_.size());
    std::uint8_t header[blf::kBaseHeaderSize + blf::kContainerHeaderSize] = {};
    std::memcpy(header, "LOBJ", 4);
    store_le<std::uint16_t>(header + 4, blf::kBaseHeaderSize);
    store_le<std::uint16_t>(header + 6, 1);
    store_le<std::uint32_t>(header + 8, object_size);
    store_le<std::uint32_t>(header + 12, blf::kLogContainer);
    store_le<std::uint16_t>(header + 16, blf::kZlib);
    store_le<std::uint32_t>(header + 24, static_cast<std::uint32_t>(objects_.size()));
    static constexpr std::uint8_t kPadding[4] = {};
    const bool ok =
        std::fwrite(header, 1, sizeof header, file_) == sizeof header &&
        std::fwrite(compressed_.data(), 1, compressed_.size(), file_) == compressed_.size() &&
        std::fwrite(kPadding, 1, object_size % 4, file_) == object_size % 4;
    file_size_ += object_size + object_size % 4;
    uncompressed_size_ += sizeof header + objects_.size();
    objects_.clear();
    return ok;
}

bool BlfWriter::write_header() {
    std::uint8_t header[blf::kFileHeaderSize] = {};
    std::memcpy(header, "LOGG", 4);
    store_le<std::uint32_t>(header + 4, blf::kFileHeaderSize);
    header[8] = kApplicationId;
    // BL library version 2.6.8.1, as python-can writes.
    header[12] = 2, header[13] = 6, header[14] = 8, header[15] = 1;
    store_le<std::uint64_t>(header + blf::kFileSizeAt, file_size_ + blf::kFileHeaderSize);
    store_le<std::uint64_t>(header + blf::kUncompressedSizeAt,
                            uncompressed_size_ + blf::kFileHeaderSize);
    store_le<std::uint32_t>(header + blf::kObjectCountAt, object_count_);
    if (start_ns_) {
        store_systemtime(header + blf::kStartTimeAt, *start_ns_);
        store_systemtime(header + blf::kStopTimeAt, std::max(last_ns_, *start_ns_));
    }
    return std::fseek(file_, 0, SEEK_SET) == 0 &&
           std::fwrite(header, 1, sizeof header, file_) == sizeof header &&
           std::fseek(file_, 0, SEEK_END) == 0;
}

bool BlfWriter::finish() {
    if (!file_) return ok_;
    ok_ = write_container() && ok_;
    ok_ = write_header() && ok_;
    ok_ = std::fclose(file_) == 0 && ok_;
    file_ = nullptr;
    return ok_;
}

}  // namespace fovea::adapters::can
