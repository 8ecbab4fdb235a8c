#include "tests/modbus/fake_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace fovea::testing {

namespace {

std::uint16_t be16(const std::uint8_t* p) {
    return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}
void put16(std::vector<std::uint8_t>& out, std::uint16_t v) {
    out.push_back(static_cast<std::uint8_t>(v >> 8));
    out.push_back(static_cast<std::uint8_t>(v & 0xFF));
}

constexpr int kTableSize = 10000;

}  // namespace

FakeServer::FakeServer(int port)
    : port_(port),
      holding_(kTableSize),
      input_(kTableSize),
      coils_(kTableSize),
      discrete_(kTableSize) {
    for (int i = 0; i < kTableSize; ++i) {
        holding_[i] = holding_value(i);
        input_[i] = input_value(i);
        coils_[i] = i % 3 == 0;
        discrete_[i] = i % 2 == 0;
    }
    if (!start()) throw std::runtime_error("FakeServer: cannot listen");
}

FakeServer::~FakeServer() {
    stop();
}

bool FakeServer::start() {
    if (thread_.joinable()) return true;
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const int one = 1;
    ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = htons(static_cast<std::uint16_t>(port_));
    if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
        ::listen(listen_fd_, 8) != 0) {
        ::close(listen_fd_);
        listen_fd_ = -1;
        return false;
    }
    socklen_t len = sizeof addr;
    ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
    stopping_.store(false);
    thread_ = std::thread([this] { run(); });
    return true;
}

void FakeServer::stop() {
    if (!thread_.joinable()) return;
    stopping_.store(true);
    thread_.join();
    ::close(listen_fd_);
    listen_fd_ = -1;
}

void FakeServer::set_responder(Responder r) {
    std::lock_guard lock(mutex_);
    responder_ = std::move(r);
}

void FakeServer::set_holding(int address, std::uint16_t value) {
    std::lock_guard lock(mutex_);
    holding_[address] = value;
}

std::uint16_t FakeServer::holding(int address) const {
    std::lock_guard lock(mutex_);
    return holding_[address];
}

void FakeServer::fix_lengths(std::vector<std::uint8_t>& adu) {
    const auto length = static_cast<std::uint16_t>(adu.size() - 6);
    adu[4] = static_cast<std::uint8_t>(length >> 8);
    adu[5] = static_cast<std::uint8_t>(length & 0xFF);
}

void FakeServer::run() {
    while (!stopping_.load()) {
        pollfd p{listen_fd_, POLLIN, 0};
        if (::poll(&p, 1, 50) <= 0) continue;
        const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
        if (fd < 0) continue;
        ++connections_;
        serve(fd);
        ::close(fd);
    }
}

// Reads exactly n bytes, giving up when the peer hangs up or the server stops.
static bool read_exactly(int fd, std::uint8_t* out, std::size_t n,
                         const std::atomic<bool>& stopping) {
    std::size_t got = 0;
    while (got < n) {
        if (stopping.load()) return false;
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, 50) <= 0) continue;
        const ssize_t r = ::recv(fd, out + got, n - got, 0);
        if (r <= 0) return false;
        got += static_cast<std::size_t>(r);
    }
    return true;
}

void FakeServer::serve(int fd) {
    for (;;) {
        std::vector<std::uint8_t> adu(7);
        if (!read_exactly(fd, adu.data(), 7, stopping_)) return;
        const std::uint16_t length = be16(&adu[4]);
        if (length < 2 || length > 254) return;
        adu.resize(6 + length);
        if (!read_exactly(fd, adu.data() + 7, length - 1, stopping_)) return;
        FakeRequest request;
        FakeReply reply = answer(adu, request);
        Responder responder;
        {
            std::lock_guard lock(mutex_);
            responder = responder_;
        }
        if (responder) reply = responder(request, std::move(reply));
        for (int waited = 0; waited < reply.delay_ms; waited += 5) {
            if (stopping_.load()) return;
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        if (!reply.silent && ::send(fd, reply.bytes.data(), reply.bytes.size(), MSG_NOSIGNAL) < 0)
            return;
        if (reply.close) return;
    }
}

FakeReply FakeServer::answer(const std::vector<std::uint8_t>& adu, FakeRequest& request) {
    request.tid = be16(&adu[0]);
    request.unit = adu[6];
    request.function = adu.size() > 7 ? adu[7] : 0;
    request.index = requests_++;
    const std::uint8_t* data = adu.data() + 8;
    const std::size_t data_len = adu.size() - 8;
    std::vector<std::uint8_t> pdu{request.function};
    auto exception = [&](std::uint8_t code) {
        pdu = {static_cast<std::uint8_t>(request.function | 0x80), code};
    };
    std::lock_guard lock(mutex_);
    if (data_len < 4) {
        exception(3);
    } else {
        request.address = be16(data);
        request.count = be16(data + 2);
        const int a = request.address, n = request.count;
        const bool in_range = a + n <= kTableSize;
        switch (request.function) {
            case 1:
            case 2: {
                if (!in_range || n < 1 || n > 2000) {
                    exception(n < 1 || n > 2000 ? 3 : 2);
                    break;
                }
                const auto& table = request.function == 1 ? coils_ : discrete_;
                pdu.push_back(static_cast<std::uint8_t>((n + 7) / 8));
                for (int i = 0; i < n; i += 8) {
                    std::uint8_t byte = 0;
                    for (int b = 0; b < 8 && i + b < n; ++b)
                        byte |= static_cast<std::uint8_t>(table[a + i + b] << b);
                    pdu.push_back(byte);
                }
                break;
            }
            case 3:
            case 4: {
                if (!in_range || n < 1 || n > 125) {
                    exception(n < 1 || n > 125 ? 3 : 2);
                    break;
                }
                const auto& table = request.function == 3 ? holding_ : input_;
                pdu.push_back(static_cast<std::uint8_t>(2 * n));
                for (int i = 0; i < n; ++i) put16(pdu, table[a + i]);
                break;
            }
            case 5:  // write single coil: echo
                request.count = 1;
                ++writes_;
                if (a < kTableSize) coils_[a] = be16(data + 2) == 0xFF00;
                pdu.insert(pdu.end(), data, data + 4);
                break;
            case 6:  // write single register: echo
                request.count = 1;
                ++writes_;
                if (a < kTableSize) holding_[a] = be16(data + 2);
                pdu.insert(pdu.end(), data, data + 4);
                break;
            case 16:  // write multiple registers
                ++writes_;
                for (int i = 0;
                     i < n && a + i < kTableSize && 5 + 2 * i + 1 < static_cast<int>(data_len); ++i)
                    holding_[a + i] = be16(data + 5 + 2 * i);
                pdu.insert(pdu.end(), data, data + 4);
                break;
            default:
                exception(1);
        }
    }
    FakeReply reply;
    reply.bytes.resize(7 + pdu.size());
    std::copy(adu.begin(), adu.begin() + 7, reply.bytes.begin());
    std::copy(pdu.begin(), pdu.end(), reply.bytes.begin() + 7);
    fix_lengths(reply.bytes);
    return reply;
}

}  // namespace fovea::testing
