#include "adapters/sparkplug/disk_buffer.h"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>
#include <fstream>
#include <vector>

#include <fmt/format.h>

namespace fovea::adapters::sparkplug {

namespace {

// length, crc, samples, first_ns, last_ns
constexpr std::size_t kHeader = 4 + 4 + 4 + 8 + 8;
constexpr std::size_t kCrcFrom = 8;  // the CRC covers the header after itself, then the payload
// A record longer than this is no record of ours (a torn length field).
constexpr std::uint32_t kMaxPayload = 256u << 20;

std::int64_t steady_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

std::string errno_text() {
    return std::strerror(errno);
}

std::uint32_t crc_of(const char* header_rest, std::size_t n, std::string_view payload) {
    uLong crc = crc32(0L, Z_NULL, 0);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(header_rest), static_cast<uInt>(n));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(payload.data()),
                static_cast<uInt>(payload.size()));
    return static_cast<std::uint32_t>(crc);
}

template <typename T>
void put(char* at, T v) {
    std::memcpy(at, &v, sizeof v);
}
template <typename T>
T get(const char* at) {
    T v;
    std::memcpy(&v, at, sizeof v);
    return v;
}

bool read_exact(int fd, std::uint64_t offset, char* out, std::size_t n) {
    std::size_t done = 0;
    while (done < n) {
        const ssize_t got = ::pread(fd, out + done, n - done, static_cast<off_t>(offset + done));
        if (got <= 0) return false;
        done += static_cast<std::size_t>(got);
    }
    return true;
}

std::optional<std::uint64_t> segment_number(const std::filesystem::path& p) {
    if (p.extension() != ".seg") return std::nullopt;
    const std::string stem = p.stem().string();
    std::uint64_t n = 0;
    const auto [end, ec] = std::from_chars(stem.data(), stem.data() + stem.size(), n);
    if (ec != std::errc{} || end != stem.data() + stem.size()) return std::nullopt;
    return n;
}

}  // namespace

models::Expected<std::unique_ptr<DiskBuffer>, std::string> DiskBuffer::open(
    DiskBufferConfig config) {
    std::error_code ec;
    std::filesystem::create_directories(config.dir, ec);
    if (ec)
        return models::unexpected("cannot create the buffer folder '" + config.dir.string() +
                                  "': " + ec.message());
    std::unique_ptr<DiskBuffer> buffer(new DiskBuffer(std::move(config)));
    if (auto loaded = buffer->load(); !loaded) return models::unexpected(loaded.error());
    return buffer;
}

DiskBuffer::~DiskBuffer() {
    if (records_since_cursor_ > 0) write_cursor();
    if (tail_fd_ >= 0) {
        ::fdatasync(tail_fd_);
        ::close(tail_fd_);
    }
}

std::filesystem::path DiskBuffer::segment_path(std::uint64_t number) const {
    return config_.dir / fmt::format("{:020}.seg", number);
}

models::Expected<void, std::string> DiskBuffer::load() {
    std::vector<std::uint64_t> numbers;
    for (const auto& entry : std::filesystem::directory_iterator(config_.dir))
        if (auto n = segment_number(entry.path())) numbers.push_back(*n);
    std::sort(numbers.begin(), numbers.end());
    RecordId cursor;
    if (std::ifstream in(config_.dir / "cursor"); in) in >> cursor.segment >> cursor.index;
    for (std::uint64_t n : numbers) {
        if (n < cursor.segment) {  // all acknowledged before the last stop
            std::filesystem::remove(segment_path(n));
            continue;
        }
        Segment segment{.number = n};
        if (auto scanned = scan(segment); !scanned) return scanned;
        if (n == cursor.segment)
            while (!segment.records.empty() && segment.first_index < cursor.index) {
                segment.records.pop_front();
                ++segment.first_index;
            }
        segments_.push_back(std::move(segment));
    }
    if (segments_.empty()) segments_.push_back({.number = cursor.segment + 1});
    for (const Segment& s : segments_) {
        stats_.recovered_messages += s.records.size();
        for (const Record& r : s.records) stats_.waiting_samples += r.span.samples;
    }
    stats_.waiting_messages = stats_.recovered_messages;
    stats_.recovered_samples = stats_.waiting_samples;
    read_ = {segments_.front().number, segments_.front().first_index};
    last_sync_ns_ = steady_ns();
    return open_tail();
}

models::Expected<void, std::string> DiskBuffer::scan(Segment& segment) {
    const auto path = segment_path(segment.number);
    const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) return models::unexpected("cannot open '" + path.string() + "': " + errno_text());
    const off_t size = ::lseek(fd, 0, SEEK_END);
    std::uint64_t offset = 0;
    std::string payload;
    char header[kHeader];
    while (offset < static_cast<std::uint64_t>(size)) {
        bool whole = read_exact(fd, offset, header, kHeader);
        const auto length = whole ? get<std::uint32_t>(header) : 0;
        whole = whole && length <= kMaxPayload && offset + kHeader + length <= std::uint64_t(size);
        if (whole) {
            payload.resize(length);
            whole = read_exact(fd, offset + kHeader, payload.data(), length) &&
                    crc_of(header + kCrcFrom, kHeader - kCrcFrom, payload) ==
                        get<std::uint32_t>(header + 4);
        }
        if (!whole) {
            // A torn record (the end of a write that did not finish): cut here, so the
            // next append starts on a record boundary. Everything after it is lost.
            ++stats_.torn_records;
            stats_.torn_bytes += static_cast<std::uint64_t>(size) - offset;
            if (::ftruncate(fd, static_cast<off_t>(offset)) != 0) {
                const std::string why = errno_text();
                ::close(fd);
                return models::unexpected("cannot cut the torn tail of '" + path.string() +
                                          "' at offset " + std::to_string(offset) + ": " + why);
            }
            break;
        }
        segment.records.push_back({.offset = offset,
                                   .length = length,
                                   .span = {.samples = get<std::uint32_t>(header + 8),
                                            .first_ns = get<std::int64_t>(header + 12),
                                            .last_ns = get<std::int64_t>(header + 20)}});
        offset += kHeader + length;
    }
    segment.bytes = offset;
    stats_.bytes += offset;
    ::close(fd);
    return {};
}

models::Expected<void, std::string> DiskBuffer::open_tail() {
    if (tail_fd_ >= 0) {
        ::fdatasync(tail_fd_);
        ::close(tail_fd_);
    }
    const auto path = segment_path(segments_.back().number);
    tail_fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (tail_fd_ < 0)
        return models::unexpected("cannot write the buffer segment '" + path.string() +
                                  "': " + errno_text());
    return {};
}

BufferOverflow DiskBuffer::drop_oldest() {
    Segment& oldest = segments_.front();
    BufferOverflow lost;
    for (const Record& r : oldest.records) {
        if (r.acked) continue;
        if (lost.messages == 0 || r.span.first_ns < lost.first_ns) lost.first_ns = r.span.first_ns;
        lost.last_ns = std::max(lost.last_ns, r.span.last_ns);
        ++lost.messages;
        lost.samples += r.span.samples;
    }
    stats_.bytes -= oldest.bytes;
    std::filesystem::remove(segment_path(oldest.number));
    segments_.pop_front();
    if (read_.segment < segments_.front().number)
        read_ = {segments_.front().number, segments_.front().first_index};
    stats_.waiting_messages -= lost.messages;
    stats_.waiting_samples -= lost.samples;
    return lost;
}

models::Expected<BufferOverflow, std::string> DiskBuffer::append(std::string_view payload,
                                                                 RecordSpan span) {
    const std::uint64_t size = kHeader + payload.size();
    // Eight segments to a full buffer: an overflow drops an eighth of it.
    const std::uint64_t segment_limit = std::max<std::uint64_t>(config_.capacity_bytes / 8, 4096);
    BufferOverflow lost;
    if (segments_.back().bytes > 0 && segments_.back().bytes + size > segment_limit) {
        segments_.push_back({.number = segments_.back().number + 1});
        if (auto opened = open_tail(); !opened) return models::unexpected(opened.error());
    }
    while (segments_.size() > 1 && stats_.bytes + size > config_.capacity_bytes) {
        const BufferOverflow dropped = drop_oldest();
        if (lost.messages == 0) lost.first_ns = dropped.first_ns;
        if (dropped.messages > 0) lost.last_ns = dropped.last_ns;
        lost.messages += dropped.messages;
        lost.samples += dropped.samples;
    }
    std::string record(kHeader, '\0');
    put(record.data(), static_cast<std::uint32_t>(payload.size()));
    put(record.data() + 8, span.samples);
    put(record.data() + 12, span.first_ns);
    put(record.data() + 20, span.last_ns);
    put(record.data() + 4, crc_of(record.data() + kCrcFrom, kHeader - kCrcFrom, payload));
    record.append(payload);
    // One write(2): a process killed around it leaves the whole record or a torn tail.
    std::size_t done = 0;
    while (done < record.size()) {
        const ssize_t n = ::write(tail_fd_, record.data() + done, record.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0)
            return models::unexpected("cannot write the buffer segment '" +
                                      segment_path(segments_.back().number).string() +
                                      "': " + errno_text());
        done += static_cast<std::size_t>(n);
    }
    Segment& tail = segments_.back();
    tail.records.push_back(
        {.offset = tail.bytes, .length = static_cast<std::uint32_t>(payload.size()), .span = span});
    tail.bytes += size;
    stats_.bytes += size;
    ++stats_.appended_messages;
    stats_.appended_samples += span.samples;
    ++stats_.waiting_messages;
    stats_.waiting_samples += span.samples;
    stats_.overflow_messages += lost.messages;
    stats_.overflow_samples += lost.samples;
    unsynced_bytes_ += size;
    if (unsynced_bytes_ >= config_.sync_bytes || steady_ns() - last_sync_ns_ >= config_.sync_ns)
        sync();
    return lost;
}

void DiskBuffer::sync() {
    if (records_since_cursor_ > 0) write_cursor();
    if (tail_fd_ >= 0) ::fdatasync(tail_fd_);
    unsynced_bytes_ = 0;
    last_sync_ns_ = steady_ns();
}

DiskBuffer::Record* DiskBuffer::find(RecordId id) {
    for (Segment& s : segments_) {
        if (s.number != id.segment) continue;
        if (id.index < s.first_index || id.index - s.first_index >= s.records.size())
            return nullptr;
        return &s.records[id.index - s.first_index];
    }
    return nullptr;
}

bool DiskBuffer::read_in_segment() const {
    for (const Segment& s : segments_)
        if (s.number == read_.segment) return read_.index - s.first_index < s.records.size();
    return false;
}

models::Expected<std::optional<BufferedRecord>, std::string> DiskBuffer::next() {
    Record* r = nullptr;
    while (true) {
        // Past the end of a finished segment: on to the next one.
        while (!read_in_segment() && read_.segment < segments_.back().number) {
            ++read_.segment;
            for (const Segment& s : segments_)
                if (s.number == read_.segment) read_.index = s.first_index;
        }
        r = find(read_);
        // After a rewind, records acknowledged out of order are not sent again.
        if (!r || !r->acked) break;
        ++read_.index;
    }
    if (!r) return std::optional<BufferedRecord>{};
    BufferedRecord out{.id = read_, .span = r->span, .payload = std::string(r->length, '\0')};
    const auto path = segment_path(read_.segment);
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    const bool read = fd >= 0 && read_exact(fd, r->offset + kHeader, out.payload.data(), r->length);
    const std::string why = errno_text();
    if (fd >= 0) ::close(fd);
    if (!read)
        return models::unexpected("cannot read the buffer segment '" + path.string() +
                                  "' at offset " + std::to_string(r->offset) + ": " + why);
    ++read_.index;
    return std::optional<BufferedRecord>(std::move(out));
}

void DiskBuffer::acknowledge(RecordId id) {
    Record* r = find(id);
    if (!r || r->acked) return;  // dropped by an overflow meanwhile, or a second PUBACK
    r->acked = true;
    --stats_.waiting_messages;
    stats_.waiting_samples -= r->span.samples;
    settle_front();
    if (records_since_cursor_ >= config_.cursor_records ||
        (records_since_cursor_ > 0 && steady_ns() - last_cursor_ns_ >= config_.sync_ns))
        write_cursor();
}

void DiskBuffer::settle_front() {
    while (true) {
        Segment& front = segments_.front();
        while (!front.records.empty() && front.records.front().acked) {
            front.records.pop_front();
            ++front.first_index;
            ++records_since_cursor_;
        }
        if (!front.records.empty() || segments_.size() == 1) return;
        stats_.bytes -= front.bytes;
        std::filesystem::remove(segment_path(front.number));
        segments_.pop_front();
    }
}

void DiskBuffer::write_cursor() {
    const auto path = config_.dir / "cursor";
    const auto temporary = config_.dir / "cursor.new";
    records_since_cursor_ = 0;
    last_cursor_ns_ = steady_ns();
    {
        std::ofstream out(temporary, std::ios::trunc);
        out << segments_.front().number << ' ' << segments_.front().first_index << '\n';
        if (!out) return;  // the old cursor stays: records are sent again, none lost
    }
    std::error_code ec;
    std::filesystem::rename(temporary, path, ec);
    if (!ec) ++stats_.cursor_writes;
}

void DiskBuffer::rewind() {
    read_ = {segments_.front().number, segments_.front().first_index};
}

bool DiskBuffer::empty() const {
    return stats_.waiting_messages == 0;
}

DiskBufferStats DiskBuffer::stats() const {
    return stats_;
}

}  // namespace fovea::adapters::sparkplug
