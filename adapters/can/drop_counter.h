#pragma once
// The kernel's count of frames a socket lost because its receive queue was full
// (SO_RXQ_OVFL: a 32-bit counter, socket(7), attached to every received frame) turned
// into a 64-bit total that survives the counter wrapping and the socket being reopened.
// Thread contract: one thread (the bus's).

#include <cstdint>

namespace fovea::adapters::can {

class DropCounter {
  public:
    // Folds in the counter value a frame carried; returns how many frames were lost since
    // the previous value (modulo 2^32, so a wrap from 0xFFFFFFFF to 3 counts 4).
    std::uint64_t update(std::uint32_t kernel_count) {
        const std::uint32_t delta = kernel_count - last_;  // unsigned: wraps by definition
        last_ = kernel_count;
        total_ += delta;
        return delta;
    }
    // A new socket counts from zero again.
    void new_socket() { last_ = 0; }
    std::uint64_t total() const { return total_; }

  private:
    std::uint32_t last_ = 0;
    std::uint64_t total_ = 0;
};

}  // namespace fovea::adapters::can
