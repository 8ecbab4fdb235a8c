#include "adapters/modbus/decode.h"

#include <bit>
#include <cassert>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace fovea::adapters::modbus {

namespace {

std::uint16_t swap_bytes(std::uint16_t w) {
    return static_cast<std::uint16_t>((w << 8) | (w >> 8));
}

// The value's bits, most significant word first, whatever order the device uses.
std::uint64_t assemble(const PointConfig& p, std::span<const std::uint16_t> words) {
    const int n = width_of(p.type);
    assert(static_cast<int>(words.size()) >= n);
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) {
        std::uint16_t w = words[p.word_order == Order::Big ? i : n - 1 - i];
        if (p.byte_order == Order::Little) w = swap_bytes(w);
        v = (v << 16) | w;
    }
    return v;
}

void disassemble(const PointConfig& p, std::uint64_t v, std::vector<std::uint16_t>& out) {
    const int n = width_of(p.type);
    out.assign(n, 0);
    for (int i = n - 1; i >= 0; --i) {
        std::uint16_t w = static_cast<std::uint16_t>(v & 0xFFFF);
        v >>= 16;
        if (p.byte_order == Order::Little) w = swap_bytes(w);
        out[p.word_order == Order::Big ? i : n - 1 - i] = w;
    }
}

struct Range {
    double min, max;
};

Range range_of(DataType t) {
    switch (t) {
        case DataType::Bool:
        case DataType::Bit:
            return {0, 1};
        case DataType::Int16:
            return {-32768.0, 32767.0};
        case DataType::UInt16:
            return {0, 65535.0};
        case DataType::Int32:
            return {-2147483648.0, 2147483647.0};
        case DataType::UInt32:
            return {0, 4294967295.0};
        // 2^63 and 2^64 themselves are out of range; the doubles just below them are in.
        case DataType::Int64:
            return {-9223372036854775808.0, std::nextafter(9223372036854775808.0, 0.0)};
        case DataType::UInt64:
            return {0, std::nextafter(18446744073709551616.0, 0.0)};
        case DataType::Float32:
            return {-std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
        case DataType::Float64:
            return {-std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    }
    return {0, 0};
}

}  // namespace

double decode_raw(const PointConfig& p, std::span<const std::uint16_t> words) {
    const std::uint64_t v = assemble(p, words);
    switch (p.type) {
        case DataType::Bool:
            return v != 0 ? 1.0 : 0.0;
        case DataType::Bit:
            return static_cast<double>((v >> p.bit) & 1u);
        case DataType::Int16:
            return static_cast<std::int16_t>(v);
        case DataType::UInt16:
            return static_cast<std::uint16_t>(v);
        case DataType::Int32:
            return static_cast<std::int32_t>(v);
        case DataType::UInt32:
            return static_cast<std::uint32_t>(v);
        case DataType::Int64:
            return static_cast<double>(static_cast<std::int64_t>(v));
        case DataType::UInt64:
            return static_cast<double>(v);
        case DataType::Float32:
            return std::bit_cast<float>(static_cast<std::uint32_t>(v));
        case DataType::Float64:
            return std::bit_cast<double>(v);
    }
    return 0.0;
}

double to_physical(const PointConfig& p, double raw) {
    const double inverse = 1.0 / p.scale;
    const double n = std::nearbyint(inverse);
    if (n >= 2 && std::abs(inverse - n) < 1e-9 * n) return raw / n + p.offset;
    return raw * p.scale + p.offset;
}

const std::string* label_of(const PointConfig& p, std::int64_t raw) {
    for (const auto& l : p.labels)
        if (l.value == raw) return &l.label;
    return nullptr;
}

models::Quality value_quality(const PointConfig& p, double raw) {
    using models::Quality;
    using models::QualityReason;
    if (!std::isfinite(raw)) return Quality::bad(QualityReason::SensorFailure);
    // A raw value no table entry can name (a fraction, or a UInt64 beyond int64) is out of
    // range too; it must not reach the conversion, which is undefined for it.
    constexpr double kInt64End = 9223372036854775808.0;  // 2^63
    const bool nameable = raw == std::trunc(raw) && raw >= -kInt64End && raw < kInt64End;
    if (!p.labels.empty() && (!nameable || !label_of(p, static_cast<std::int64_t>(raw))))
        return Quality::uncertain(QualityReason::EngineeringUnitsExceeded);
    return Quality::good();
}

models::Expected<std::vector<std::uint16_t>, std::string> encode(const PointConfig& p,
                                                                 double physical) {
    auto fail = [](std::string why) { return models::unexpected(std::move(why)); };
    if (!std::isfinite(physical)) return fail("the value is not a finite number");
    double raw = (physical - p.offset) / p.scale;
    const bool integer = p.type != DataType::Float32 && p.type != DataType::Float64;
    if (integer) raw = std::nearbyint(raw);
    const Range r = range_of(p.type);
    if (!(raw >= r.min && raw <= r.max))
        return fail(fmt::format("{} (raw {}) does not fit {} ({} .. {})", physical, raw,
                                to_string(p.type), r.min, r.max));
    std::uint64_t bits = 0;
    switch (p.type) {
        case DataType::Bool:
        case DataType::Bit:
            bits = raw != 0 ? 1 : 0;
            break;
        case DataType::Int16:
        case DataType::Int32:
        case DataType::Int64:
            bits = static_cast<std::uint64_t>(static_cast<std::int64_t>(raw));
            break;
        case DataType::UInt16:
        case DataType::UInt32:
        case DataType::UInt64:
            bits = static_cast<std::uint64_t>(raw);
            break;
        case DataType::Float32:
            bits = std::bit_cast<std::uint32_t>(static_cast<float>(raw));
            break;
        case DataType::Float64:
            bits = std::bit_cast<std::uint64_t>(raw);
            break;
    }
    std::vector<std::uint16_t> out;
    disassemble(p, bits, out);
    return out;
}

}  // namespace fovea::adapters::modbus
