#pragma once
// The system-call side of the SocketCAN source: opening a CAN_RAW socket with the
// options Fovea needs, reading frames in batches with recvmmsg(2), and turning the
// kernel's struct can_frame / canfd_frame into a CanFrame.
// Thread contract: a BatchReceiver belongs to one thread.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include "adapters/can/frame.h"

namespace fovea::adapters::can::detail {

struct CanSocketOptions {
    bool fd = false;                     // CAN_RAW_FD_FRAMES
    int receive_buffer_bytes = 8 << 20;  // SO_RCVBUF(FORCE); the kernel doubles it
};

struct OpenedSocket {
    int fd = -1;
    int receive_buffer_bytes = 0;  // what the kernel granted
};

// socket(PF_CAN, SOCK_RAW, CAN_RAW), non-blocking and close-on-exec, receiving every
// identifier and every error class (CAN_RAW_ERR_FILTER = CAN_ERR_MASK), with
// SO_TIMESTAMPNS and SO_RXQ_OVFL on, bound to `interface`. On failure `what` names
// the step ("bind to vcan0") and the error says why.
std::error_code open_can_socket(const std::string& interface, const CanSocketOptions& options,
                                OpenedSocket& out, std::string& what);
// Whether `interface` is administratively up (IFF_UP), asked through `fd`.
std::error_code interface_up(int fd, const std::string& interface, bool& up);

// `bytes` is what recvmsg returned for one frame: CAN_MTU (16) for classic, CANFD_MTU
// (72) for FD. Returns false for any other size.
bool to_can_frame(const void* data, std::size_t bytes, CanFrame& out);

struct ReceivedFrame {
    CanFrame frame;
    bool has_time = false;         // SCM_TIMESTAMPNS was attached
    bool has_drop_count = false;   // SO_RXQ_OVFL was attached
    std::uint32_t drop_count = 0;  // the socket's cumulative drop counter
    bool malformed = false;        // a size to_can_frame() does not know
};

class BatchReceiver {
  public:
    explicit BatchReceiver(std::size_t batch);
    ~BatchReceiver();
    BatchReceiver(const BatchReceiver&) = delete;
    BatchReceiver& operator=(const BatchReceiver&) = delete;

    // One recvmmsg(MSG_DONTWAIT) call: returns the frames received (possibly none when
    // nothing was waiting: error would_block), or the error the socket reported.
    std::error_code receive(int fd, std::span<const ReceivedFrame>& frames);

  private:
    struct Buffers;
    std::unique_ptr<Buffers> buffers_;
    std::vector<ReceivedFrame> frames_;
};

}  // namespace fovea::adapters::can::detail
