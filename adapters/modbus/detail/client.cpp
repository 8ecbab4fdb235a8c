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

models::Unexpected<std::string> failed(std::string why) {
    return models::unexpected(std::move(why));
}

// Waits for a non-blocking connect() to finish.
models::Expected<void, std::string> finish_connect(int s, std::int64_t timeout_ns) {
    pollfd p{s, POLLOUT, 0};
    int rc;
    do rc = ::poll(&p, 1, to_ms(timeout_ns));
    while (rc < 0 && errno == EINTR);
    if (rc == 0) return failed("connection timed out");
    int err = 0;
    socklen_t len = sizeof err;
    if (rc < 0 || ::getsockopt(s, SOL_SOCKET, SO_ERROR, &err, &len) < 0) err = errno;
    if (err != 0) return failed(std::strerror(err));
    return {};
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

models::Expected<void, std::string> Client::connect() {
    if (connected_) return {};
    if (!ctx_)
        return failed(
            fmt::format("libmodbus cannot make a context for this line: {}", std::strerror(errno)));
    auto connected = line_.transport == Transport::Tcp ? connect_tcp() : connect_rtu();
    connected_ = connected.has_value();
    return connected;
}

models::Expected<void, std::string> Client::connect_tcp() {
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_NUMERICSERV;
    addrinfo* found = nullptr;
    const std::string port = std::to_string(line_.port);
    if (const int rc = ::getaddrinfo(line_.host.c_str(), port.c_str(), &hints, &found); rc != 0)
        return failed(fmt::format("{}:{}: {}", line_.host, line_.port, ::gai_strerror(rc)));
    std::string error = fmt::format("{}:{}: no address", line_.host, line_.port);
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
        const auto finished = [&] {
            auto done = finish_connect(s, line_.connect_timeout_ns);
            if (!done) why = std::move(done).error();
            return done.has_value();
        };
        if (::connect(s, a->ai_addr, a->ai_addrlen) == 0 || (errno == EINPROGRESS && finished())) {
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
    if (!ok) return failed(std::move(error));
    return {};
}

models::Expected<void, std::string> Client::connect_rtu() {
    if (modbus_connect(ctx_) != 0)
        return failed(fmt::format("{}: {}", line_.serial, modbus_strerror(errno)));
    if (const int s = modbus_get_socket(ctx_); s >= FD_SETSIZE) {
        modbus_close(ctx_);
        return failed(fd_guard_message(s));
    }
    return {};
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
std::optional<std::string> Client::stray_bytes() const {
    int pending = 0;
    if (::ioctl(fd(), FIONREAD, &pending) != 0 || pending <= 0) return std::nullopt;
    return fmt::format("{} unexpected bytes followed the reply", pending);
}

// The first reply after a recovery on a serial line might itself be a late answer (one
// later than the drain waited for) of the same shape as the one expected. If so, the real
// answer follows it: wait one response timeout for a second reply before trusting it.
std::optional<std::string> Client::second_reply() {
    if (!suspect_) return std::nullopt;
    pollfd p{fd(), POLLIN, 0};
    int rc;
    do rc = ::poll(&p, 1, to_ms(response_timeout_ns_));
    while (rc < 0 && errno == EINTR);
    if (rc <= 0) {
        suspect_ = false;
        return std::nullopt;
    }
    return "a second reply followed the first after a timeout: the first was a late answer to "
           "an earlier request";
}

PollResult Client::classify(int rc, int expected) {
    if (rc == expected) {
        if (auto stray = stray_bytes()) return {Outcome::Malformed, 0, std::move(*stray)};
        if (auto late = second_reply()) return {Outcome::Malformed, 0, std::move(*late)};
        return {Outcome::Ok};
    }
    if (rc >= 0)
        return {Outcome::Malformed, 0,
                fmt::format("asked for {} values, the reply holds {}", expected, rc)};
    const int e = errno;
    std::string why = modbus_strerror(e);
    if (e == ETIMEDOUT) return {Outcome::Timeout, 0, std::move(why)};
    if (e > MODBUS_ENOBASE && e < MODBUS_ENOBASE + MODBUS_EXCEPTION_MAX) {
        if (auto stray = stray_bytes()) return {Outcome::Malformed, 0, std::move(*stray)};
        const int code = e - MODBUS_ENOBASE;
        return {Outcome::Exception, code, fmt::format("exception {}: {}", code, why)};
    }
    switch (e) {
        case EMBBADCRC:
        case EMBBADDATA:
        case EMBBADEXC:
        case EMBUNKEXC:
        case EMBMDATA:
        case EMBBADSLAVE:
            return {Outcome::Malformed, 0, std::move(why)};
        default:
            return {Outcome::LinkLost, 0, std::move(why)};
    }
}

PollResult Client::read(Table table, int address, int count, std::span<std::uint16_t> words,
                        std::span<std::uint8_t> bits) {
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
    return classify(rc, count);
}

PollResult Client::write(Table table, int address, std::span<const std::uint16_t> words) {
    int rc = -1, expected = 1;
    if (table == Table::Coil) {
        rc = modbus_write_bit(ctx_, address, words[0] != 0 ? 1 : 0);
    } else if (words.size() == 1) {
        rc = modbus_write_register(ctx_, address, words[0]);
    } else {
        expected = static_cast<int>(words.size());
        rc = modbus_write_registers(ctx_, address, expected, words.data());
    }
    return classify(rc, expected);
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
