#pragma once
// Ring<T>: the history of one signal. Fixed capacity, one writer, any number of
// readers, nobody locks. When full, the oldest entry is overwritten and counted.
//
// Thread contract: push() from one thread only (the engine thread); every const
// member from any thread, concurrently with push().
//
// How readers stay consistent without locks (a seqlock per ring, after H.-J. Boehm,
// "Can Seqlocks Get Along with Programming Language Memory Models?", MSPC 2012):
// slots are words accessed atomically, so there is no data race. Before it overwrites
// a slot the writer announces the index it is about to write (`claimed_`), then stores
// the slot's words with release order; a reader loads words with acquire order and
// then re-reads `claimed_`. A reader that saw any word of a new write therefore also
// sees its claim, so every copied index older than claimed_ - capacity (possibly
// overwritten mid-copy) is detected and the read retried. On x86 release stores and
// acquire loads are plain moves, so this costs nothing over relaxed accesses; and
// unlike fences, ThreadSanitizer understands it.
//
// merge() inserts entries into the past (samples that arrived late): it rewrites the
// slots from the insertion point on. Readers see it through a second counter, odd
// while a merge writes (`merging_`, stored before the slots like `claimed_`): a copy
// that began before or overlapped a merge is retried. A merge moves entries to higher
// indices, so readers that follow the ring by index compare merges() and re-read.

#include <atomic>
#include <bit>
#include <cassert>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <span>
#include <type_traits>
#include <vector>

namespace fovea::models {

template <class T>
concept RingEntry = std::is_trivially_copyable_v<T> && std::is_standard_layout_v<T> && sizeof(T) %
                            sizeof(std::uint64_t) ==
                        0 &&
                    requires(const T& e) {
    { e.t_ns } -> std::convertible_to<std::int64_t>;
};

template <RingEntry T>
class Ring {
  public:
    // Capacity is rounded up to a power of two, at least 2. No slot is read before it is
    // written, so the storage may stay uninitialised: its untouched pages then cost no
    // memory until the ring fills (a replay of a short log). `resident` zeroes it now
    // instead, so all of it is in use from the start and the process's memory does not
    // grow while it runs (HistoryPolicy::resident says why that matters).
    explicit Ring(std::size_t min_capacity, bool resident = false)
        : capacity_(std::bit_ceil(min_capacity < 2 ? std::size_t{2} : min_capacity)),
          mask_(capacity_ - 1),
          words_(resident ? new std::uint64_t[capacity_ * kWords]()
                          : new std::uint64_t[capacity_ * kWords]) {}
    Ring(const Ring&) = delete;
    Ring& operator=(const Ring&) = delete;

    // Writer thread only.
    void push(const T& entry) {
        const std::uint64_t index = next_++;
        claimed_.store(index + 1, std::memory_order_relaxed);
        store(index, entry);
        published_.store(index + 1, std::memory_order_release);
    }

    // Writer thread only. Inserts `entries` (sorted by t_ns) in time order. An entry at a
    // time already held is left out (so is the second of two at one time), and so is one
    // older than everything held once the ring has wrapped (its place is gone). The
    // positions in `entries` of what went in are appended to `inserted`. One pass over
    // the entries from the insertion point on: a batch costs its size plus the entries
    // newer than its oldest, once.
    void merge(std::span<const T> entries, std::vector<std::size_t>& inserted) {
        if (entries.empty()) return;
        const std::uint64_t end = next_;
        const std::uint64_t oldest = end > capacity_ ? end - capacity_ : 0;
        const std::uint64_t from = lower_bound(oldest, end, entries.front().t_ns);
        copy(from, end, tail_);
        merged_.clear();
        std::size_t k = 0;
        const std::size_t inserted_before = inserted.size();
        for (std::size_t i = 0; i < entries.size(); ++i) {
            const T& e = entries[i];
            while (k < tail_.size() && tail_[k].t_ns < e.t_ns) merged_.push_back(tail_[k++]);
            const bool held = (k < tail_.size() && tail_[k].t_ns == e.t_ns) ||
                              (!merged_.empty() && merged_.back().t_ns == e.t_ns);
            const bool place_gone = from == oldest && oldest > 0 && merged_.empty();
            if (held || place_gone) continue;
            merged_.push_back(e);
            inserted.push_back(i);
        }
        const std::uint64_t added = inserted.size() - inserted_before;
        if (added == 0) return;
        merged_.insert(merged_.end(), tail_.begin() + static_cast<std::ptrdiff_t>(k), tail_.end());
        const std::uint64_t new_end = end + added;
        // Slots below the new oldest index are another entry's now: not written.
        const std::uint64_t write_from =
            std::max(from, new_end > capacity_ ? new_end - capacity_ : std::uint64_t{0});
        const std::uint64_t seq = merging_.load(std::memory_order_relaxed);
        merging_.store(seq + 1, std::memory_order_relaxed);
        claimed_.store(new_end, std::memory_order_relaxed);
        for (std::uint64_t index = write_from; index < new_end; ++index)
            store(index, merged_[static_cast<std::size_t>(index - from)]);
        next_ = new_end;
        published_.store(new_end, std::memory_order_release);
        merging_.store(seq + 2, std::memory_order_release);
    }

    std::size_t capacity() const { return capacity_; }
    // How many merges have rewritten the ring (an index may hold another entry since).
    std::uint64_t merges() const { return merging_.load(std::memory_order_acquire) / 2; }
    // Entries pushed since construction; the index of the next entry.
    std::uint64_t written() const { return published_.load(std::memory_order_acquire); }
    // Entries lost to wrap-around.
    std::uint64_t overwritten() const {
        const std::uint64_t n = written();
        return n > capacity_ ? n - capacity_ : 0;
    }

    std::optional<T> latest() const {
        for (;;) {
            const std::uint64_t seq = merging_.load(std::memory_order_acquire);
            const std::uint64_t end = published_.load(std::memory_order_acquire);
            if (end == 0) return std::nullopt;
            T entry;
            load(end - 1, entry);
            if (still_valid(end - 1) && unmerged_since(seq)) return entry;
        }
    }

    struct Window {
        std::uint64_t first_index = 0;  // ring index of out[0]
        // True when part of the requested time range is no longer held: the ring has
        // wrapped past it (or, rarely, the writer lapped the reader three times).
        bool truncated = false;
    };

    // Copies, oldest first, every entry with from_ns <= t_ns <= to_ns into `out`
    // (cleared first; reuse it to avoid allocating). Entries must have been pushed in
    // non-decreasing t_ns order.
    Window read_window(std::int64_t from_ns, std::int64_t to_ns, std::vector<T>& out) const {
        for (int attempt = 0;; ++attempt) {
            const std::uint64_t seq = merging_.load(std::memory_order_acquire);
            const std::uint64_t end = published_.load(std::memory_order_acquire);
            const std::uint64_t oldest = end > capacity_ ? end - capacity_ : 0;
            const std::uint64_t first = lower_bound(oldest, end, from_ns);
            const std::uint64_t last = upper_bound(first, end, to_ns);
            copy(first, last, out);
            if (!unmerged_since(seq)) {
                --attempt;  // a merge is no lapping writer: it ends, try again
                continue;
            }
            const std::uint64_t valid_from = oldest_valid();
            // A slot overwritten during the search only moves the answers down, and only
            // if it lies at or above `first`; below that, nothing we return was touched.
            if (valid_from <= first) {
                const bool wrapped_past_start =
                    first == oldest && oldest > 0 && (out.empty() || out.front().t_ns > from_ns);
                return {first, wrapped_past_start};
            }
            if (attempt == 3) {
                // The writer keeps lapping us: return what is certainly valid.
                const std::uint64_t drop = std::min<std::uint64_t>(valid_from - first, out.size());
                out.erase(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(drop));
                return {first + drop, true};
            }
        }
    }

    // Copies entries by index, [first, first + count), clipped to what is still held.
    // Returns the index of out[0].
    std::uint64_t read(std::uint64_t first, std::size_t count, std::vector<T>& out) const {
        for (;;) {
            const std::uint64_t seq = merging_.load(std::memory_order_acquire);
            const std::uint64_t end = published_.load(std::memory_order_acquire);
            const std::uint64_t oldest = end > capacity_ ? end - capacity_ : 0;
            const std::uint64_t from = std::max(first, oldest);
            const std::uint64_t to = std::min<std::uint64_t>(end, first + count);
            if (from >= to) {
                out.clear();
                if (unmerged_since(seq)) return from;
                continue;
            }
            copy(from, to, out);
            if (oldest_valid() <= from && unmerged_since(seq)) return from;
        }
    }

  private:
    static constexpr std::size_t kWords = sizeof(T) / sizeof(std::uint64_t);
    static constexpr std::size_t kTimeWord = offsetof(T, t_ns) / sizeof(std::uint64_t);
    static_assert(offsetof(T, t_ns) % sizeof(std::uint64_t) == 0 && sizeof(T::t_ns) == 8);

    // Oldest index that no write in progress can have touched.
    std::uint64_t oldest_valid() const {
        const std::uint64_t claimed = claimed_.load(std::memory_order_relaxed);
        return claimed > capacity_ ? claimed - capacity_ : 0;
    }
    bool still_valid(std::uint64_t index) const { return oldest_valid() <= index; }
    // No merge ran or began since merging_ read `seq` (loaded before the copy; the copy's
    // acquire loads keep this load after them).
    bool unmerged_since(std::uint64_t seq) const {
        return seq % 2 == 0 && merging_.load(std::memory_order_relaxed) == seq;
    }
    void store(std::uint64_t index, const T& entry) {
        std::uint64_t raw[kWords];
        std::memcpy(raw, &entry, sizeof(T));
        std::uint64_t* slot = &words_[(index & mask_) * kWords];
        for (std::size_t w = 0; w < kWords; ++w)
            Word(slot[w]).store(raw[w], std::memory_order_release);
    }

    void load(std::uint64_t index, T& entry) const {
        std::uint64_t raw[kWords];
        std::uint64_t* slot = &words_[(index & mask_) * kWords];
        for (std::size_t w = 0; w < kWords; ++w)
            raw[w] = Word(slot[w]).load(std::memory_order_acquire);
        std::memcpy(&entry, raw, sizeof(T));
    }
    std::int64_t load_time(std::uint64_t index) const {
        return static_cast<std::int64_t>(
            Word(words_[(index & mask_) * kWords + kTimeWord]).load(std::memory_order_acquire));
    }
    // Copies [from, to) as at most two runs of words (the ring may wrap once). `out`
    // is resized without clearing first, so a reused buffer is not zeroed every read.
    void copy(std::uint64_t from, std::uint64_t to, std::vector<T>& out) const {
        out.resize(static_cast<std::size_t>(to - from));
        static_assert(alignof(T) <= alignof(std::uint64_t));
        std::uint64_t* dst = reinterpret_cast<std::uint64_t*>(static_cast<void*>(out.data()));
        while (from < to) {
            const std::size_t slot = static_cast<std::size_t>(from & mask_);
            const std::size_t run =
                static_cast<std::size_t>(std::min<std::uint64_t>(to - from, capacity_ - slot));
            std::uint64_t* src = &words_[slot * kWords];
            for (std::size_t w = 0; w < run * kWords; ++w)
                dst[w] = Word(src[w]).load(std::memory_order_acquire);
            dst += run * kWords;
            from += run;
        }
    }
    // First index in [lo, hi) whose time is >= t. A slot overwritten during the search
    // holds a newer time, which only moves the answer down; the caller re-checks.
    std::uint64_t lower_bound(std::uint64_t lo, std::uint64_t hi, std::int64_t t) const {
        while (lo < hi) {
            const std::uint64_t mid = lo + (hi - lo) / 2;
            if (load_time(mid) < t)
                lo = mid + 1;
            else
                hi = mid;
        }
        return lo;
    }
    // First index in [lo, hi) whose time is > t.
    std::uint64_t upper_bound(std::uint64_t lo, std::uint64_t hi, std::int64_t t) const {
        while (lo < hi) {
            const std::uint64_t mid = lo + (hi - lo) / 2;
            if (load_time(mid) <= t)
                lo = mid + 1;
            else
                hi = mid;
        }
        return lo;
    }

    const std::size_t capacity_;
    const std::size_t mask_;
    using Word = std::atomic_ref<std::uint64_t>;
    const std::unique_ptr<std::uint64_t[]> words_;         // accessed only through Word
    alignas(64) std::atomic<std::uint64_t> published_{0};  // entries completely written
    alignas(64) std::atomic<std::uint64_t> claimed_{0};    // entries whose write has begun
    std::atomic<std::uint64_t> merging_{0};                // 2 x merges, +1 while one writes
    std::uint64_t next_ = 0;                               // writer's own copy of claimed_
    std::vector<T> tail_, merged_;                         // merge()'s scratch, writer's own
};

}  // namespace fovea::models
