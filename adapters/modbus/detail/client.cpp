#include "adapters/modbus/detail/client.h"

#include <modbus/modbus.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <chrono>
#include <cstring>

#include <fmt/format.h>

namespace fovea::adapters::modbus::detail {

namespace {

int to_ms(std::int64_t ns) {
    return static_cast<int>(std::clamp<std::int64_t>(ns / 1'000'000, 1, 600'000));
}

void set_timeout(modbus_t* ctx, std::int64_t ns, int (*setter)(modbus_t*, uint32_t, uint32_t)) {
    const auto us = std::max<std::int64_t>(ns / 1000, 1);
    setter(ctx, static_cast<uint32_t>(us / 1'000'000), static_cast<uint32_t>(us % 1'000'000));
}

// libmodbus waits for replies with select(), whose fd_set holds descriptors below
// FD_SETSIZE only; FD_SET on a larger one writes past the set (glibc aborts with
// _FORTIFY_SOURCE, or corrupts the stack without it).
std::string fd_guard_message(int fd) {
    return fmt::format(
        "file descriptor {} is at or above FD_SETSIZE ({}), which libmodbus cannot wait on "
        "with select(); refusing the connection (close other files, or lower their number)",
        fd, FD_SETSIZE);
}

// Waits for a non-blocking connect() to finish.
bool finish_connect(int s, std::int64_t timeout_ns, std::string& error) {
    pollfd p{s, POLLOUT, 0};
    int rc;
    do rc = ::poll(&p, 1, to_ms(timeout_ns));
    while (rc < 0 && errno == EINTR);
    if (rc == 0) {
        error = "connection timed out";
        return false;
    }
    int err = 0;
    socklen_t len = sizeof err;
    if (rc < 0 || ::getsockopt(s, SOL_SOCKET, SO_ERROR, &err, &len) < 0) err = errno;
    if (err != 0) {
        error = std::strerror(err);
        return false;
    }
    return true;
}

}  // namespace

Client::Client(const LineConfig& line) : line_(line) {
    if (line.transport == Transport::Tcp) {
        ctx_ = modbus_new_tcp_pi(line.host.c_str(), std::to_string(line.port).c_str());
    } else {
        ctx_ = modbus_new_rtu(line.serial.c_str(), line.baud, line.parity, line.data_bits,
                              line.stop_bits);
    }
    if (ctx_) modbus_set_error_recovery(ctx_, MODBUS_ERROR_RECOVERY_NONE);  // we recover ourselves
}

Client::~Client() {
    close();
    if (ctx_) modbus_free(ctx_);
}

int Client::fd() const {
    return ctx_ ? modbus_get_socket(ctx_) : -1;
}

bool Client::connect(std::string& error) {
    if (connected_) return true;
    if (!ctx_) {
        error =
            fmt::format("libmodbus cannot make a context for this line: {}", std::strerror(errno));
        return false;
    }
    connected_ = line_.transport == Transport::Tcp ? connect_tcp(error) : connect_rtu(error);
    return connected_;
}

bool Client::connect_tcp(std::string& error) {
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_NUMERICSERV;
    addrinfo* found = nullptr;
    const std::string port = std::to_string(line_.port);
    if (const int rc = ::getaddrinfo(line_.host.c_str(), port.c_str(), &hints, &found); rc != 0) {
        error = fmt::format("{}:{}: {}", line_.host, line_.port, ::gai_strerror(rc));
        return false;
    }
    error = fmt::format("{}:{}: no address", line_.host, line_.port);
    bool ok = false;
    for (addrinfo* a = found; a && !ok; a = a->ai_next) {
        const int s =
            ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
        if (s < 0) {
            error = fmt::format("{}:{}: socket: {}", line_.host, line_.port, std::strerror(errno));
            continue;
        }
        if (s >= FD_SETSIZE) {
            error = fd_guard_message(s);
            ::close(s);
            break;  // every further socket would get a number as high
        }
        std::string why;
        if (::connect(s, a->ai_addr, a->ai_addrlen) == 0 ||
            (errno == EINPROGRESS && finish_connect(s, line_.connect_timeout_ns, why))) {
            const int one = 1;
            ::setsockopt(s, IPPROTO_TCP, TCP_NODELAY, &one,
                         sizeof one);  // one request, one segment
            modbus_set_socket(ctx_, s);
            ok = true;
        } else {
            error = fmt::format("connect to {}:{}: {}", line_.host, line_.port,
                                why.empty() ? std::strerror(errno) : why);
            ::close(s);
        }
    }
    ::freeaddrinfo(found);
    return ok;
}

bool Client::connect_rtu(std::string& error) {
    if (modbus_connect(ctx_) != 0) {
        error = fmt::format("{}: {}", line_.serial, modbus_strerror(errno));
        return false;
    }
    if (const int s = modbus_get_socket(ctx_); s >= FD_SETSIZE) {
        error = fd_guard_message(s);
        modbus_close(ctx_);
        return false;
    }
    return true;
}

void Client::close() {
    if (!connected_) return;
    modbus_close(ctx_);
    modbus_set_socket(ctx_, -1);
    connected_ = false;
}

void Client::select_device(const DeviceConfig& device) {
    modbus_set_slave(ctx_, device.unit_id);
    set_timeout(ctx_, device.response_timeout_ns, modbus_set_response_timeout);
    set_timeout(ctx_, device.byte_timeout_ns, modbus_set_byte_timeout);
    response_timeout_ns_ = device.response_timeout_ns;
}

// libmodbus reads as many bytes as the function code and byte count announce; anything
// more the device sent is still queued. A reply with a tail is not trusted: its framing
// (and so its values) may be off, and the tail would be taken for the next reply.
bool Client::stray_bytes(std::string& error) const {
    int pending = 0;
    if (::ioctl(fd(), FIONREAD, &pending) != 0 || pending <= 0) return false;
    error = fmt::format("{} unexpected bytes followed the reply", pending);
    return true;
}

// The first reply after a recovery on a serial line might itself be a late answer (one
// later than the drain waited for) of the same shape as the one expected. If so, the real
// answer follows it: wait one response timeout for a second reply before trusting it.
bool Client::second_reply(std::string& error) {
    if (!suspect_) return false;
    pollfd p{fd(), POLLIN, 0};
    int rc;
    do rc = ::poll(&p, 1, to_ms(response_timeout_ns_));
    while (rc < 0 && errno == EINTR);
    if (rc <= 0) {
        suspect_ = false;
        return false;
    }
    error =
        "a second reply followed the first after a timeout: the first was a late answer to an "
        "earlier request";
    return true;
}

PollResult Client::classify(int rc, int expected, std::string& error) {
    if (rc == expected)
        return stray_bytes(error) || second_reply(error) ? PollResult{Outcome::Malformed}
                                                         : PollResult{Outcome::Ok};
    if (rc >= 0) {
        error = fmt::format("asked for {} values, the reply holds {}", expected, rc);
        return {Outcome::Malformed};
    }
    const int e = errno;
    error = modbus_strerror(e);
    if (e == ETIMEDOUT) return {Outcome::Timeout};
    if (e > MODBUS_ENOBASE && e < MODBUS_ENOBASE + MODBUS_EXCEPTION_MAX) {
        if (stray_bytes(error)) return {Outcome::Malformed};
        error = fmt::format("exception {}: {}", e - MODBUS_ENOBASE, error);
        return {Outcome::Exception, e - MODBUS_ENOBASE};
    }
    switch (e) {
        case EMBBADCRC:
        case EMBBADDATA:
        case EMBBADEXC:
        case EMBUNKEXC:
        case EMBMDATA:
        case EMBBADSLAVE:
            return {Outcome::Malformed};
        default:
            return {Outcome::LinkLost};
    }
}

PollResult Client::read(Table table, int address, int count, std::span<std::uint16_t> words,
                        std::span<std::uint8_t> bits, std::string& error) {
    int rc = -1;
    switch (table) {
        case Table::Coil:
            assert(static_cast<int>(bits.size()) == count);
            rc = modbus_read_bits(ctx_, address, count, bits.data());
            break;
        case Table::DiscreteInput:
            assert(static_cast<int>(bits.size()) == count);
            rc = modbus_read_input_bits(ctx_, address, count, bits.data());
            break;
        case Table::Holding:
            assert(static_cast<int>(words.size()) == count);
            rc = modbus_read_registers(ctx_, address, count, words.data());
            break;
        case Table::Input:
            assert(static_cast<int>(words.size()) == count);
            rc = modbus_read_input_registers(ctx_, address, count, words.data());
            break;
    }
    return classify(rc, count, error);
}

PollResult Client::write(Table table, int address, std::span<const std::uint16_t> words,
                         std::string& error) {
    int rc = -1, expected = 1;
    if (table == Table::Coil) {
        rc = modbus_write_bit(ctx_, address, words[0] != 0 ? 1 : 0);
    } else if (words.size() == 1) {
        rc = modbus_write_register(ctx_, address, words[0]);
    } else {
        expected = static_cast<int>(words.size());
        rc = modbus_write_registers(ctx_, address, expected, words.data());
    }
    return classify(rc, expected, error);
}

void Client::recover() {
    if (line_.transport == Transport::Tcp) {
        close();
        return;
    }
    drain_serial();
    suspect_ = true;
}

void Client::drain_serial() {
    const int s = fd();
    if (s < 0) return;
    // RTU frames carry no transaction id: a late reply of the same shape as the next one
    // would be taken for it. Listen until the line has been quiet for two response
    // timeouts, discarding what arrives (at most eight in all, so a chattering line cannot
    // hold the poller forever). A reply later than that is beyond protection.
    const auto give_up =
        std::chrono::steady_clock::now() + std::chrono::nanoseconds(8 * response_timeout_ns_);
    std::uint8_t sink[256];
    while (std::chrono::steady_clock::now() < give_up) {
        pollfd p{s, POLLIN, 0};
        const int rc = ::poll(&p, 1, to_ms(2 * response_timeout_ns_));
        if (rc < 0 && errno == EINTR) continue;
        if (rc <= 0) break;
        const ssize_t n = ::read(s, sink, sizeof sink);
        if (n <= 0) break;
        discarded_ += static_cast<std::uint64_t>(n);
    }
    modbus_flush(ctx_);
}

}  // namespace fovea::adapters::modbus::detail
