#pragma once
// One CAN or CAN FD frame as Fovea carries it from a bus or a log to the decoder and
// the recorder. Mirrors SocketCAN's struct canfd_frame, plus capture time and bus.

#include <array>
#include <cstdint>

namespace fovea::adapters::can {

struct CanFrame {
    enum Flags : std::uint8_t {
        kExtended = 1 << 0,  // 29-bit identifier
        kFd = 1 << 1,        // CAN FD frame (up to 64 bytes)
        kBrs = 1 << 2,       // FD bit-rate switch
        kEsi = 1 << 3,       // FD error state indicator
        kRemote = 1 << 4,    // remote transmission request (classic CAN only)
        kError = 1 << 5,     // SocketCAN error frame: `id` holds the CAN_ERR_* class bits
        // FD: the flags byte carried CANFD_FDF (0x04; linux/can.h: set in every CAN FD
        // frame the kernel gives since CAN XL, 6.0), kept so that a recording writes
        // candump's "##<flags>" digit as the kernel gave it ("##5", not "##1").
        kFdf = 1 << 6,
    };

    std::int64_t t_ns = 0;  // capture time, ns since the Unix epoch (or log start)
    std::uint32_t id = 0;   // identifier without flag bits
    std::uint8_t len = 0;   // payload bytes: 0..8 classic, 0..64 FD
    std::uint8_t flags = 0;
    std::uint16_t bus = 0;  // index of the bus within its session or log
    std::array<std::uint8_t, 64> data{};

    bool extended() const { return flags & kExtended; }
    bool fd() const { return flags & kFd; }
    bool remote() const { return flags & kRemote; }
    bool error() const { return flags & kError; }
};

}  // namespace fovea::adapters::can
