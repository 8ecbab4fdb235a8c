#include "adapters/can/encoder.h"

#include <cmath>
#include <cstring>

#include "adapters/can/detail/dbc_parser.h"

namespace fovea::adapters::can {

bool encode_signal(const DbcSignal& s, double physical, std::span<std::uint8_t, 64> data) {
    bool exact = std::isfinite(physical);
    std::uint64_t raw = 0;
    const double scaled = exact ? (physical - s.offset) / (s.factor != 0 ? s.factor : 1.0) : 0.0;
    if (s.type == ValueType::Float32) {
        const auto f = static_cast<float>(scaled);
        std::uint32_t bits;
        std::memcpy(&bits, &f, 4);
        raw = bits;
    } else if (s.type == ValueType::Float64) {
        std::memcpy(&raw, &scaled, 8);
    } else {
        const double r = std::nearbyint(scaled);
        const double lo = s.is_signed ? -std::ldexp(1.0, static_cast<int>(s.length) - 1) : 0.0;
        const double hi = s.is_signed ? std::ldexp(1.0, static_cast<int>(s.length) - 1) - 1
                                      : std::ldexp(1.0, static_cast<int>(s.length)) - 1;
        const double clamped = r < lo ? lo : r > hi ? hi : r;
        exact = exact && clamped == r;
        raw = s.is_signed ? static_cast<std::uint64_t>(static_cast<std::int64_t>(clamped))
                          : static_cast<std::uint64_t>(clamped);
    }
    // Bit k of the raw value (from the LSB for Intel; from the MSB for Motorola, which
    // for_each_bit visits first) goes to its frame position.
    std::uint32_t k = 0;
    detail::for_each_bit(s, [&](int pos) {
        const std::uint32_t bit = s.order == ByteOrder::LittleEndian ? k : s.length - 1 - k;
        const auto byte = static_cast<std::size_t>(pos / 8);
        const auto mask = static_cast<std::uint8_t>(1u << (pos % 8));
        if ((raw >> bit) & 1)
            data[byte] |= mask;
        else
            data[byte] &= static_cast<std::uint8_t>(~mask);
        ++k;
        return true;
    });
    return exact;
}

}  // namespace fovea::adapters::can
