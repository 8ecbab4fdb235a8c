#pragma once
// The layout of Vector's Binary Logging Format as far as CAN goes. Vector publishes no
// specification; this follows Tobias Lorenz's Vector BLF library (GPL, whose structures
// python-can's blf.py also follows): a 144-byte file header "LOGG", then objects, each
// with a 16-byte base header "LOBJ" and a version 1 or 2 header, padded to the next
// object by (object size % 4) bytes. CAN objects live inside LOG_CONTAINER objects whose
// payload is zlib-compressed (or stored), and an object may continue in the next
// container. Offsets below are from the start of an object's body (after its header).

#include <cstdint>

namespace fovea::adapters::can::detail::blf {

inline constexpr std::uint32_t kFileHeaderSize = 144;
inline constexpr std::uint32_t kBaseHeaderSize = 16;  // "LOBJ", header size, version, size, type
inline constexpr std::uint32_t kHeaderV1Size = 32;    // + flags, client, version, timestamp
inline constexpr std::uint32_t kHeaderV2Size = 40;    // + original timestamp
inline constexpr std::uint32_t kContainerHeaderSize = 16;  // method, reserved, uncompressed size

// File header fields (offsets from the file's start).
inline constexpr std::size_t kFileSizeAt = 16;
inline constexpr std::size_t kUncompressedSizeAt = 24;
inline constexpr std::size_t kObjectCountAt = 32;
inline constexpr std::size_t kStartTimeAt = 40;  // SYSTEMTIME: 8 x uint16
inline constexpr std::size_t kStopTimeAt = 56;

// Object types.
inline constexpr std::uint32_t kCanMessage = 1;
inline constexpr std::uint32_t kLogContainer = 10;
inline constexpr std::uint32_t kCanErrorExt = 73;
inline constexpr std::uint32_t kCanMessage2 = 86;
inline constexpr std::uint32_t kCanFdMessage = 100;
inline constexpr std::uint32_t kCanFdMessage64 = 101;

// Container compression methods.
inline constexpr std::uint16_t kStored = 0;
inline constexpr std::uint16_t kZlib = 2;

// Object header flags: the unit of the timestamp.
inline constexpr std::uint32_t kTimeTenMicros = 1;
inline constexpr std::uint32_t kTimeOneNanos = 2;

// CAN_MESSAGE / CAN_MESSAGE2: channel u16, flags u8, dlc u8, id u32, data[8]
// (CAN_MESSAGE2 adds frame length, bit count and reserved bytes after).
inline constexpr std::uint32_t kCanMessageSize = 16;
inline constexpr std::uint8_t kMessageTx = 0x01;
inline constexpr std::uint8_t kMessageRemote = 0x80;
inline constexpr std::uint32_t kExtendedId = 0x80000000u;

// CAN_FD_MESSAGE: channel u16, flags u8, dlc u8, id u32, frame length u32, bit count u8,
// FD flags u8, valid data bytes u8, reserved[5], data[64].
inline constexpr std::uint32_t kCanFdMessageSize = 84;
inline constexpr std::uint8_t kFdEdl = 0x01;
inline constexpr std::uint8_t kFdBrs = 0x02;
inline constexpr std::uint8_t kFdEsi = 0x04;

// CAN_FD_MESSAGE_64: channel u8, dlc u8, valid data bytes u8, tx count u8, id u32,
// frame length u32, flags u32, arbitration and data bit timing u32 x2, BRS and CRC
// delimiter time offsets u32 x2, bit count u16, direction u8, ext data offset u8,
// crc u32; then the data.
inline constexpr std::uint32_t kCanFdMessage64Size = 40;
inline constexpr std::uint32_t kFd64Remote = 0x0010;
inline constexpr std::uint32_t kFd64Edl = 0x1000;
inline constexpr std::uint32_t kFd64Brs = 0x2000;
inline constexpr std::uint32_t kFd64Esi = 0x4000;

// CAN_ERROR_EXT: channel u16, length u16, flags u32, ecc u8, position u8, dlc u8,
// reserved u8, frame length u32, id u32, flags ext u16, reserved u16, data[8].
inline constexpr std::uint32_t kCanErrorExtSize = 32;

}  // namespace fovea::adapters::can::detail::blf
