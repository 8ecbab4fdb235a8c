#pragma once
// Little-endian integers and floats at a byte address, as BLF and MDF4 store them.
// Unaligned loads through memcpy (one instruction on x86-64 and ARM64).

#include <bit>
#include <cstdint>
#include <cstring>

namespace fovea::adapters::can::detail {

static_assert(std::endian::native == std::endian::little,
              "the binary log readers load little-endian fields directly");

template <class T>
inline T load_le(const std::uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline std::uint16_t load_u16(const std::uint8_t* p) {
    return load_le<std::uint16_t>(p);
}
inline std::uint32_t load_u32(const std::uint8_t* p) {
    return load_le<std::uint32_t>(p);
}
inline std::uint64_t load_u64(const std::uint8_t* p) {
    return load_le<std::uint64_t>(p);
}

template <class T>
inline void store_le(std::uint8_t* p, T v) {
    std::memcpy(p, &v, sizeof v);
}

}  // namespace fovea::adapters::can::detail
