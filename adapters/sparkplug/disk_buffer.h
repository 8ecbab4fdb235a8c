#pragma once
// The edge's store and forward (Eclipse Sparkplug 3.0.0, 6.4.5 is_historical): a bounded
// ring of segment files in one folder that holds encoded NDATA payloads while the broker
// cannot take them, oldest first, until the broker acknowledges each (QoS 1 PUBACK).
//
// On disk: segments named NNNNNNNNNNNNNNNNNNNN.seg (the segment's number, counting up),
// each a run of records [length u32][crc32 u32][samples u32][first_ns i64][last_ns i64]
// [payload], native byte order (a buffer stays on its machine); the CRC (zlib) covers
// everything after itself. The file "cursor" says "SEGMENT RECORD" of the first record
// not yet acknowledged; it is replaced by rename, so it is either old or new: an old one
// sends a few records again (the control room keeps one sample per time), never fewer.
// It is rewritten once it moved over `cursor_records` records, or on the next move once
// `sync_ns` passed, and at close and sync(), not per PUBACK: a crash sends the records it
// moved over since then again (as historical, which the control room's rings deduplicate by time).
//
// Crash safety: a record is one write(2); kill -9 keeps what the kernel has. A record cut
// short (a power loss, or a process killed inside the write) fails its length or CRC:
// open() cuts the segment there and counts it as torn. fsync policy: fdatasync after
// `sync_bytes` appended or `sync_ns` since the last one, and at close; a power loss loses
// at most that much.
//
// When a record does not fit in `capacity_bytes`, the oldest segments are dropped (with
// what they held that was not yet acknowledged: the overflow, returned).
// Thread contract: one thread at a time (the edge publisher calls it under its mutex, from
// its publishing thread and from libmosquitto's PUBACK handler).

#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "models/expected.h"

namespace fovea::adapters::sparkplug {

// What a record says about its payload, kept beside it for the overflow report.
struct RecordSpan {
    std::uint32_t samples = 0;
    std::int64_t first_ns = 0;  // data time of the oldest sample in it
    std::int64_t last_ns = 0;   // and of the newest
};

struct RecordId {
    std::uint64_t segment = 0;
    std::uint32_t index = 0;
    bool operator==(const RecordId&) const = default;
};

struct BufferedRecord {
    RecordId id;
    RecordSpan span;
    std::string payload;
};

// Records lost to a full buffer, in one append.
struct BufferOverflow {
    std::uint64_t messages = 0;
    std::uint64_t samples = 0;
    std::int64_t first_ns = 0;
    std::int64_t last_ns = 0;
};

struct DiskBufferStats {
    std::uint64_t waiting_messages = 0;  // not yet acknowledged
    std::uint64_t waiting_samples = 0;
    std::uint64_t bytes = 0;  // on disk
    std::uint64_t appended_messages = 0;
    std::uint64_t appended_samples = 0;
    std::uint64_t overflow_messages = 0;
    std::uint64_t overflow_samples = 0;
    std::uint64_t torn_records = 0;  // cut at open()
    std::uint64_t torn_bytes = 0;
    std::uint64_t recovered_messages = 0;  // waiting when open() found them
    std::uint64_t recovered_samples = 0;
    std::uint64_t cursor_writes = 0;  // times the cursor file was replaced
};

struct DiskBufferConfig {
    std::filesystem::path dir;
    std::uint64_t capacity_bytes = 1ull << 30;
    std::uint64_t sync_bytes = 1u << 20;
    std::int64_t sync_ns = 100'000'000;
    std::uint32_t cursor_records = 64;
};

class DiskBuffer {
  public:
    // Creates the folder, or reads what an earlier edge left in it (torn tails cut).
    static models::Expected<std::unique_ptr<DiskBuffer>, std::string> open(DiskBufferConfig config);
    ~DiskBuffer();
    DiskBuffer(const DiskBuffer&) = delete;
    DiskBuffer& operator=(const DiskBuffer&) = delete;

    // Appends one record; the oldest segments make room if they must.
    models::Expected<BufferOverflow, std::string> append(std::string_view payload, RecordSpan span);
    // The next record not handed out since the last rewind(), oldest first.
    models::Expected<std::optional<BufferedRecord>, std::string> next();
    // The broker has it. Records are acknowledged in any order; the cursor moves over
    // the acknowledged run at the front, and segments behind it are deleted.
    void acknowledge(RecordId id);
    // The connection went away: what was handed out and not acknowledged is handed
    // out again.
    void rewind();
    // Nothing waits (all acknowledged).
    bool empty() const;
    DiskBufferStats stats() const;
    // fdatasync now (the policy above does it by itself).
    void sync();

  private:
    struct Record {
        std::uint64_t offset;
        std::uint32_t length;  // payload bytes
        RecordSpan span;
        bool acked = false;
    };
    struct Segment {
        std::uint64_t number;
        std::uint64_t bytes = 0;
        std::deque<Record> records;
        std::uint32_t first_index = 0;  // index of records.front() (acknowledged ones leave)
    };

    explicit DiskBuffer(DiskBufferConfig config) : config_(std::move(config)) {}
    models::Expected<void, std::string> load();
    models::Expected<void, std::string> scan(Segment& segment);
    models::Expected<void, std::string> open_tail();
    std::filesystem::path segment_path(std::uint64_t number) const;
    BufferOverflow drop_oldest();
    void write_cursor();
    void settle_front();
    Record* find(RecordId id);
    bool read_in_segment() const;  // read_ names a record of its segment

    const DiskBufferConfig config_;
    std::deque<Segment> segments_;  // oldest first; back() is written
    int tail_fd_ = -1;
    RecordId read_;  // the next record next() hands out
    std::uint64_t unsynced_bytes_ = 0;
    std::int64_t last_sync_ns_ = 0;
    std::uint64_t records_since_cursor_ = 0;  // acknowledged off the front since the cursor
    std::int64_t last_cursor_ns_ = 0;
    DiskBufferStats stats_;
};

}  // namespace fovea::adapters::sparkplug
