#include "adapters/can/decoder.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <map>

#include <fmt/format.h>

namespace fovea::adapters::can {

static_assert(std::endian::native == std::endian::little,
              "the extraction below assumes a little-endian host");

namespace {

enum Kind : std::uint8_t { kBigEndian = 1, kSigned = 2, kWide = 4, kFloat32 = 8, kFloat64 = 16 };

// How to pull one signal out of a payload (see decoder.h).
struct Extractor {
    std::uint64_t mask;
    std::uint8_t offset;  // byte offset of the 8-byte load (at most 56: the load stays in 64 bytes)
    std::uint8_t shift;   // Intel: right shift; Motorola: right shift of the byte-swapped word
    std::uint8_t length;
    std::uint8_t kind;
    std::uint8_t need;  // payload bytes the signal needs
};

Extractor compile_extractor(const DbcSignal& s) {
    Extractor x{};
    x.length = static_cast<std::uint8_t>(s.length);
    x.mask = s.length == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << s.length) - 1;
    if (s.is_signed) x.kind |= kSigned;
    if (s.type == ValueType::Float32) x.kind |= kFloat32;
    if (s.type == ValueType::Float64) x.kind |= kFloat64;
    if (s.order == ByteOrder::LittleEndian) {
        const std::uint32_t off = std::min<std::uint32_t>(s.start_bit / 8, 56);
        const std::uint32_t shift = s.start_bit - 8 * off;
        x.offset = static_cast<std::uint8_t>(off);
        x.shift = static_cast<std::uint8_t>(shift);
        if (shift + s.length > 64) x.kind |= kWide;  // one more byte, from data[offset + 8]
        x.need = static_cast<std::uint8_t>((s.start_bit + s.length - 1) / 8 + 1);
    } else {
        // Motorola: start_bit names the MSB in the DBC's sawtooth numbering; in a
        // big-endian bit stream (bit 0 = MSB of byte 0) that is position `msb`.
        const std::uint32_t msb = s.start_bit / 8 * 8 + (7 - s.start_bit % 8);
        const std::uint32_t off = std::min<std::uint32_t>(msb / 8, 56);
        const std::uint32_t first = msb - 8 * off;
        x.kind |= kBigEndian;
        x.offset = static_cast<std::uint8_t>(off);
        if (first + s.length <= 64) {
            x.shift = static_cast<std::uint8_t>(64 - first - s.length);
        } else {
            x.kind |= kWide;
            x.shift =
                static_cast<std::uint8_t>(72 - first - s.length);  // right shift of the 9th byte
        }
        x.need = static_cast<std::uint8_t>((msb + s.length - 1) / 8 + 1);
    }
    return x;
}

inline std::uint64_t extract(const std::uint8_t* data, const Extractor& x) {
    std::uint64_t w;
    std::memcpy(&w, data + x.offset, 8);
    std::uint64_t v;
    if (!(x.kind & kBigEndian)) {
        v = w >> x.shift;
        if (x.kind & kWide) [[unlikely]]
            v |= static_cast<std::uint64_t>(data[x.offset + 8]) << (64 - x.shift);
    } else {
        w = __builtin_bswap64(w);
        if (!(x.kind & kWide)) [[likely]]
            v = w >> x.shift;
        else
            v = (w << (8 - x.shift)) | (data[x.offset + 8] >> x.shift);
    }
    return v & x.mask;
}

inline double physical(std::uint64_t raw, const Extractor& x, double factor, double offset,
                       std::int64_t& as_int) {
    if (x.kind & (kFloat32 | kFloat64)) {
        as_int = static_cast<std::int64_t>(raw);
        if (x.kind & kFloat32) {
            float f;
            const auto bits = static_cast<std::uint32_t>(raw);
            std::memcpy(&f, &bits, 4);
            return static_cast<double>(f) * factor + offset;
        }
        double d;
        std::memcpy(&d, &raw, 8);
        return d * factor + offset;
    }
    if (x.kind & kSigned) {
        const std::uint64_t sign = std::uint64_t{1} << (x.length - 1);
        as_int = static_cast<std::int64_t>((raw ^ sign) - sign);
        return static_cast<double>(as_int) * factor + offset;
    }
    as_int = static_cast<std::int64_t>(raw);
    return static_cast<double>(raw) * factor + offset;
}

// SAE J1939-71 5.1.4 (transmitted signal ranges) and 5.1.5 (discrete parameters): a
// parameter whose top byte is 0xFE carries an error indicator, 0xFF "not available"; a
// 2- or 4-bit discrete parameter the same with its top bits (10/11, 1110/1111).
// `bits` is 0 for signals the rule does not cover.
inline models::Quality j1939_quality(std::uint64_t raw, std::uint8_t bits) {
    using models::Quality;
    using models::QualityReason;
    const std::uint64_t all = (std::uint64_t{1} << bits) - 1;
    if (bits <= 4) {
        if (raw == all) return Quality::bad(QualityReason::NotAvailable);
        if (raw == all - 1) return Quality::bad(QualityReason::SensorFailure);
        return Quality::good();
    }
    const std::uint64_t top = raw >> (bits - 8);
    if (top == 0xFF) return Quality::bad(QualityReason::NotAvailable);
    if (top == 0xFE) return Quality::bad(QualityReason::SensorFailure);
    return Quality::good();
}

// The width j1939_quality() judges a signal by, or 0 when it has no indicator.
std::uint8_t j1939_indicator_bits(const DbcSignal& s) {
    if (s.is_signed || s.type != ValueType::Integer) return 0;
    if (s.length == 2 || s.length == 4 || (s.length % 8 == 0 && s.length <= 32))
        return static_cast<std::uint8_t>(s.length);
    return 0;
}

}  // namespace

struct Decoder::Compiled {
    struct Signal {
        Extractor x;
        double factor, offset;
        std::uint32_t id;             // global signal index
        std::int16_t switch_slot;     // where this switch keeps its raw value; -1: not a switch
        std::uint8_t indicator_bits;  // J1939 error / not-available check; 0: none
    };
    // The signals gated by one switch: segments of switch values, each selecting a
    // group (a run of `members`). Small switches get a dense value -> segment table.
    struct Mux {
        std::uint32_t switch_slot;
        std::vector<std::uint32_t>
            dense;  // value -> segment + 1 (0: none), when the switch is at most 10 bits
        struct Segment {
            std::uint64_t lo, hi;
            std::uint32_t begin, end;  // into members
        };
        std::vector<Segment> segments;
        std::vector<std::uint16_t> members;  // local signal indices
    };
    const DbcMessage* def = nullptr;
    std::uint32_t size = 0;
    std::uint16_t database = 0;
    std::vector<Signal> signals;        // local, in file order
    std::vector<std::uint16_t> always;  // signals that are not multiplexed
    std::vector<Mux> muxes;             // a switch's own mux comes before the muxes it gates
};

namespace {

void build_mux(const DbcMessage& m, int switch_index, std::uint32_t slot,
               Decoder::Compiled::Mux& mux) {
    mux.switch_slot = slot;
    std::vector<std::uint64_t> cuts;  // segment boundaries
    std::vector<std::uint16_t> gated;
    for (std::size_t i = 0; i < m.signals.size(); ++i) {
        const auto& s = m.signals[i];
        if (s.mux_switch != switch_index) continue;
        gated.push_back(static_cast<std::uint16_t>(i));
        for (const auto& [lo, hi] : s.mux_ranges) {
            cuts.push_back(lo);
            if (hi != ~std::uint64_t{0}) cuts.push_back(hi + 1);
        }
    }
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    for (std::size_t c = 0; c < cuts.size(); ++c) {
        const std::uint64_t lo = cuts[c];
        const std::uint64_t hi = c + 1 < cuts.size() ? cuts[c + 1] - 1 : ~std::uint64_t{0};
        Decoder::Compiled::Mux::Segment seg{lo, hi, static_cast<std::uint32_t>(mux.members.size()),
                                            0};
        for (auto i : gated)
            for (const auto& [rlo, rhi] : m.signals[i].mux_ranges)
                if (rlo <= lo && hi <= rhi) {
                    mux.members.push_back(i);
                    break;
                }
        seg.end = static_cast<std::uint32_t>(mux.members.size());
        if (seg.end > seg.begin) mux.segments.push_back(seg);
    }
    const std::uint32_t bits = m.signals[static_cast<std::size_t>(switch_index)].length;
    if (bits <= 10) {
        mux.dense.assign(std::size_t{1} << bits, 0);
        for (std::size_t g = 0; g < mux.segments.size(); ++g)
            for (std::uint64_t v = mux.segments[g].lo;
                 v <= mux.segments[g].hi && v < mux.dense.size(); ++v)
                mux.dense[v] = static_cast<std::uint32_t>(g + 1);
    }
}

std::uint64_t hash_key(std::uint32_t key) {
    return (key * 0x9E3779B97F4A7C15ull) >> 32;
}

}  // namespace

Decoder::Decoder(std::vector<Database> databases, DecoderOptions options,
                 models::Diagnostics* diagnostics)
    : databases_(std::move(databases)), standard_(2048, -1) {
    struct Key {
        std::uint32_t key;
        std::uint32_t message;
    };
    std::vector<Key> extended_keys;
    std::map<std::uint32_t, std::uint32_t> taken;  // key -> message, for conflicts
    std::size_t switch_slots = 0;
    for (std::size_t d = 0; d < databases_.size(); ++d) {
        const Database& db = databases_[d];
        for (const DbcMessage& m : db.messages) {
            const auto index = static_cast<std::uint32_t>(messages_.size());
            const bool declared_j1939 = m.extended && (db.j1939 || m.j1939);
            const bool by_pgn = declared_j1939 || (m.extended && options.j1939);
            // Keys: standard IDs as they are, extended with bit 31, PGNs with bit 30.
            const std::uint32_t key = !m.extended ? m.id
                                      : by_pgn    ? (j1939_pgn(m.id) | 0x40000000u)
                                                  : (m.id | 0x80000000u);
            if (auto [it, fresh] = taken.emplace(key, index); !fresh) {
                if (diagnostics) {
                    const auto& first = message(it->second);
                    diagnostics->warning(
                        db.file, m.line, m.column,
                        fmt::format("message '{}' has the same {} as '{}' ({}:{}); '{}' is used",
                                    m.name, by_pgn ? "J1939 PGN" : "ID", first.name,
                                    databases_[messages_[it->second].database].file, first.line,
                                    first.name));
                }
                continue;
            }
            any_pgn_ = any_pgn_ || by_pgn;
            Compiled c;
            c.def = &m;
            c.size = m.size;
            c.database = static_cast<std::uint16_t>(d);
            std::map<int, std::uint32_t> slot_of;  // switch signal -> slot
            for (const auto& s : m.signals)
                if (s.mux_switch >= 0 && !slot_of.contains(s.mux_switch))
                    slot_of.emplace(s.mux_switch, static_cast<std::uint32_t>(slot_of.size()));
            switch_slots = std::max(switch_slots, slot_of.size());
            for (std::size_t i = 0; i < m.signals.size(); ++i) {
                const auto& s = m.signals[i];
                const auto id = static_cast<std::uint32_t>(signals_.size());
                signals_.push_back({&s, &m, index, static_cast<std::uint16_t>(d)});
                const auto slot = slot_of.find(static_cast<int>(i));
                c.signals.push_back(
                    {compile_extractor(s), s.factor, s.offset, id,
                     static_cast<std::int16_t>(
                         slot == slot_of.end() ? -1 : static_cast<int>(slot->second)),
                     declared_j1939 ? j1939_indicator_bits(s) : std::uint8_t{0}});
                if (s.mux_switch < 0) c.always.push_back(static_cast<std::uint16_t>(i));
            }
            // Order the muxes so that a switch is decoded before the signals it gates:
            // by depth of the switch in its chain.
            std::vector<std::pair<int, int>> order;  // (depth, switch)
            for (const auto& [sw, slot] : slot_of) {
                int depth = 0;
                for (int at = m.signals[static_cast<std::size_t>(sw)].mux_switch; at >= 0;
                     at = m.signals[static_cast<std::size_t>(at)].mux_switch)
                    ++depth;
                order.emplace_back(depth, sw);
            }
            std::sort(order.begin(), order.end());
            for (const auto& [depth, sw] : order) {
                c.muxes.emplace_back();
                build_mux(m, sw, slot_of[sw], c.muxes.back());
            }
            max_signals_ = std::max(max_signals_, m.signals.size());
            messages_.push_back(std::move(c));
            if (!m.extended)
                standard_[m.id] = static_cast<std::int32_t>(index);
            else
                extended_keys.push_back({key, index});
        }
    }
    std::size_t capacity = 16;
    while (capacity < extended_keys.size() * 2) capacity *= 2;
    extended_.assign(capacity, 0);
    extended_mask_ = static_cast<std::uint32_t>(capacity - 1);
    for (const auto& k : extended_keys) {
        auto at = hash_key(k.key) & extended_mask_;
        while (extended_[at] != 0) at = (at + 1) & extended_mask_;
        extended_[at] = static_cast<std::uint64_t>(k.key) << 32 | (k.message + 1);
    }
    switch_raw_.assign(switch_slots, 0);
    switch_present_.assign(switch_slots, 0);
}

Decoder::~Decoder() = default;
Decoder::Decoder(Decoder&&) noexcept = default;
Decoder& Decoder::operator=(Decoder&&) noexcept = default;

const DbcMessage& Decoder::message(std::uint32_t i) const {
    return *messages_[i].def;
}
std::size_t Decoder::message_count() const {
    return messages_.size();
}

int Decoder::find(const CanFrame& f) const {
    if (!f.extended()) return f.id < 2048 ? standard_[f.id] : -1;
    auto lookup = [&](std::uint32_t key) -> int {
        for (auto at = hash_key(key) & extended_mask_;; at = (at + 1) & extended_mask_) {
            const std::uint64_t e = extended_[at];
            if (e == 0) return -1;
            if (static_cast<std::uint32_t>(e >> 32) == key)
                return static_cast<int>(static_cast<std::uint32_t>(e) - 1);
        }
    };
    const int exact = lookup((f.id & 0x1FFFFFFFu) | 0x80000000u);
    if (exact >= 0 || !any_pgn_) return exact;
    return lookup(j1939_pgn(f.id & 0x1FFFFFFFu) | 0x40000000u);
}

std::size_t Decoder::decode(const CanFrame& f, std::span<DecodedValue> out, Result* result) {
    ++stats_.frames;
    if (f.flags & (CanFrame::kRemote | CanFrame::kError)) {
        ++stats_.ignored;
        if (result) *result = Result::Ignored;
        return 0;
    }
    const int index = find(f);
    if (index < 0) {
        ++stats_.unknown;
        if (result) *result = Result::Unknown;
        return 0;
    }
    if (result) *result = Result::Decoded;
    ++stats_.decoded;
    const Compiled& m = messages_[static_cast<std::size_t>(index)];
    const std::uint8_t len = f.len;
    if (len < m.size)
        ++stats_.short_frames;
    else if (len > m.size)
        ++stats_.long_frames;
    const std::uint8_t* data = f.data.data();
    std::size_t n = 0;
    std::uint64_t missing = 0;
    auto emit = [&](const Compiled::Signal& s) {
        if (s.x.need > len) [[unlikely]] {
            ++missing;
            return false;
        }
        const std::uint64_t raw = extract(data, s.x);
        DecodedValue& v = out[n++];
        v.signal = s.id;
        v.value = physical(raw, s.x, s.factor, s.offset, v.raw);
        v.quality = models::Quality::good();
        if (s.indicator_bits) [[unlikely]] {
            v.quality = j1939_quality(raw, s.indicator_bits);
            if (!v.quality.is_good()) v.value = std::numeric_limits<double>::quiet_NaN();
        }
        if (s.switch_slot >= 0) {
            switch_raw_[static_cast<std::size_t>(s.switch_slot)] = raw;
            switch_present_[static_cast<std::size_t>(s.switch_slot)] = 1;
        }
        return true;
    };
    if (!m.muxes.empty()) std::fill(switch_present_.begin(), switch_present_.end(), 0);
    for (const auto i : m.always) emit(m.signals[i]);
    for (const auto& mux : m.muxes) {
        if (!switch_present_[mux.switch_slot]) continue;
        const std::uint64_t value = switch_raw_[mux.switch_slot];
        const Compiled::Mux::Segment* seg = nullptr;
        if (!mux.dense.empty()) {
            if (const std::uint32_t g = mux.dense[value]) seg = &mux.segments[g - 1];
        } else {
            auto it = std::upper_bound(mux.segments.begin(), mux.segments.end(), value,
                                       [](std::uint64_t v, const auto& s) { return v < s.lo; });
            if (it != mux.segments.begin() && value <= (it - 1)->hi) seg = &*(it - 1);
        }
        if (!seg) continue;
        for (std::uint32_t k = seg->begin; k < seg->end; ++k) emit(m.signals[mux.members[k]]);
    }
    stats_.signals += n;
    stats_.signals_missing += missing;
    return n;
}

const std::string* Decoder::label(const DecodedValue& v) const {
    const auto& labels = signals_[v.signal].def->labels;
    if (labels.empty()) return nullptr;
    auto it = std::lower_bound(labels.begin(), labels.end(), v.raw,
                               [](const ValueLabel& l, std::int64_t raw) { return l.value < raw; });
    return it != labels.end() && it->value == v.raw ? &it->label : nullptr;
}

}  // namespace fovea::adapters::can
