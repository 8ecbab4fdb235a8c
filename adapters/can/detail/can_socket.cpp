#include "adapters/can/detail/can_socket.h"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace fovea::adapters::can::detail {

namespace {

std::error_code last_error() {
    return {errno, std::system_category()};
}

std::error_code fail(int fd, std::string& what, std::string step) {
    const std::error_code ec = last_error();
    what = std::move(step);
    if (fd >= 0) ::close(fd);
    return ec;
}

// Fills `ifr_name`; false when the name does not fit (IFNAMSIZ includes the NUL).
bool set_name(ifreq& ifr, const std::string& interface) {
    if (interface.empty() || interface.size() >= IFNAMSIZ) return false;
    std::memset(&ifr, 0, sizeof ifr);
    std::memcpy(ifr.ifr_name, interface.data(), interface.size());
    return true;
}

}  // namespace

std::error_code open_can_socket(const std::string& interface, const CanSocketOptions& options,
                                OpenedSocket& out, std::string& what) {
    ifreq ifr;
    if (!set_name(ifr, interface)) {
        what = "interface name '" + interface + "'";
        return std::make_error_code(std::errc::invalid_argument);
    }
    const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) return fail(-1, what, "socket(PF_CAN, SOCK_RAW, CAN_RAW)");
    const int on = 1;
    // CAN FD frames arrive only when asked for; a classic socket never sees them.
    if (options.fd && ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0)
        return fail(fd, what, "CAN_RAW_FD_FRAMES on " + interface);
    // Every error class: the bus state comes from CAN_ERR_CRTL / BUSOFF / RESTARTED.
    const can_err_mask_t errors = CAN_ERR_MASK;
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors) != 0)
        return fail(fd, what, "CAN_RAW_ERR_FILTER on " + interface);
    if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0)
        return fail(fd, what, "SO_TIMESTAMPNS on " + interface);
    if (::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0)
        return fail(fd, what, "SO_RXQ_OVFL on " + interface);
    // A large queue absorbs bursts while the thread is descheduled. SO_RCVBUFFORCE
    // passes net.core.rmem_max when privileged; otherwise take what SO_RCVBUF gives.
    const int wanted = options.receive_buffer_bytes;
    if (wanted > 0 && ::setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &wanted, sizeof wanted) != 0)
        (void)::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &wanted, sizeof wanted);
    int granted = 0;
    socklen_t len = sizeof granted;
    ::getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &granted, &len);
    out.receive_buffer_bytes = granted;

    if (::ioctl(fd, SIOCGIFINDEX, &ifr) != 0) return fail(fd, what, "interface " + interface);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
        return fail(fd, what, "bind to " + interface);
    out.fd = fd;
    return {};
}

std::error_code interface_up(int fd, const std::string& interface, bool& up) {
    ifreq ifr;
    if (!set_name(ifr, interface)) return std::make_error_code(std::errc::invalid_argument);
    if (::ioctl(fd, SIOCGIFFLAGS, &ifr) != 0) return last_error();
    up = (ifr.ifr_flags & IFF_UP) != 0;
    return {};
}

bool to_can_frame(const void* data, std::size_t bytes, CanFrame& out) {
    canfd_frame raw;
    if (bytes != CAN_MTU && bytes != CANFD_MTU) return false;
    std::memcpy(&raw, data, bytes);
    out.flags = 0;
    if (raw.can_id & CAN_ERR_FLAG) {
        out.flags |= CanFrame::kError;
        out.id = raw.can_id & CAN_ERR_MASK;
    } else if (raw.can_id & CAN_EFF_FLAG) {
        out.flags |= CanFrame::kExtended;
        out.id = raw.can_id & CAN_EFF_MASK;
    } else {
        out.id = raw.can_id & CAN_SFF_MASK;
    }
    if (bytes == CANFD_MTU) {
        out.flags |= CanFrame::kFd;
        if (raw.flags & CANFD_BRS) out.flags |= CanFrame::kBrs;
        if (raw.flags & CANFD_ESI) out.flags |= CanFrame::kEsi;
        if (raw.flags & CANFD_FDF) out.flags |= CanFrame::kFdf;
        out.len = raw.len > CANFD_MAX_DLEN ? CANFD_MAX_DLEN : raw.len;
    } else {
        if (raw.can_id & CAN_RTR_FLAG) out.flags |= CanFrame::kRemote;
        out.len = raw.len > CAN_MAX_DLEN ? CAN_MAX_DLEN : raw.len;
    }
    std::memcpy(out.data.data(), raw.data, out.len);
    std::memset(out.data.data() + out.len, 0, out.data.size() - out.len);
    return true;
}

struct BatchReceiver::Buffers {
    // Room for both control messages each frame can carry.
    static constexpr std::size_t kControl =
        CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t));
    explicit Buffers(std::size_t n) : messages(n), iov(n), frames(n), control(n * kControl) {}
    std::vector<mmsghdr> messages;
    std::vector<iovec> iov;
    std::vector<canfd_frame> frames;
    std::vector<unsigned char> control;
};

BatchReceiver::BatchReceiver(std::size_t batch)
    : buffers_(std::make_unique<Buffers>(batch == 0 ? 1 : batch)),
      frames_(batch == 0 ? 1 : batch) {}

BatchReceiver::~BatchReceiver() = default;

std::error_code BatchReceiver::receive(int fd, std::span<const ReceivedFrame>& frames) {
    Buffers& b = *buffers_;
    const std::size_t n = b.messages.size();
    for (std::size_t i = 0; i < n; ++i) {
        b.iov[i] = {&b.frames[i], sizeof(canfd_frame)};
        msghdr& h = b.messages[i].msg_hdr;
        h = {};
        h.msg_iov = &b.iov[i];
        h.msg_iovlen = 1;
        h.msg_control = b.control.data() + i * Buffers::kControl;
        h.msg_controllen = Buffers::kControl;
    }
    frames = {};
    const int got =
        ::recvmmsg(fd, b.messages.data(), static_cast<unsigned>(n), MSG_DONTWAIT, nullptr);
    if (got < 0) return last_error();
    for (int i = 0; i < got; ++i) {
        ReceivedFrame& r = frames_[static_cast<std::size_t>(i)];
        const mmsghdr& m = b.messages[static_cast<std::size_t>(i)];
        r = {};
        r.malformed = !to_can_frame(&b.frames[static_cast<std::size_t>(i)], m.msg_len, r.frame);
        for (cmsghdr* c = CMSG_FIRSTHDR(&m.msg_hdr); c;
             c = CMSG_NXTHDR(const_cast<msghdr*>(&m.msg_hdr), c)) {
            if (c->cmsg_level != SOL_SOCKET) continue;
            if (c->cmsg_type == SCM_TIMESTAMPNS) {
                timespec ts;
                std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
                r.frame.t_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
                r.has_time = true;
            } else if (c->cmsg_type == SO_RXQ_OVFL) {
                std::memcpy(&r.drop_count, CMSG_DATA(c), sizeof r.drop_count);
                r.has_drop_count = true;
            }
        }
    }
    frames = std::span<const ReceivedFrame>(frames_.data(), static_cast<std::size_t>(got));
    return {};
}

}  // namespace fovea::adapters::can::detail
