#pragma once
// Real peers for the Sparkplug tests: Debian's mosquitto broker as an ordinary process
// on a loopback port (no root, no service), `fovea` processes (edges and control
// rooms), mosquitto_pub and python3. Each process is ended by its own pid when its
// handle goes away.

#include <netinet/in.h>
#include <pwd.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/process.h"

namespace fovea::testing {

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}

// A port nothing listens on now (the kernel's pick).
inline int free_port() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t n = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
    ::close(fd);
    return ntohs(a.sin_port);
}

inline bool port_open(int port) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    ::close(fd);
    return ok;
}

// Debian's mosquitto with a configuration of its own in `dir`: a loopback listener,
// anonymous or with a password file and an ACL, optionally TLS; no persistence.
class Mosquitto {
  public:
    Mosquitto(std::filesystem::path dir, std::string extra_config = "allow_anonymous true\n")
        : dir_(std::move(dir)), port_(free_port()), extra_(std::move(extra_config)) {
        std::filesystem::create_directories(dir_);
        // Started as root, mosquitto would switch to the user "mosquitto", who cannot read
        // the test's keys and password files: it stays whoever runs the tests.
        const passwd* me = ::getpwuid(::geteuid());
        write_text(dir_ / "mosquitto.conf",
                   "listener " + std::to_string(port_) + " 127.0.0.1\n" +
                       (me ? "user " + std::string(me->pw_name) + "\n" : std::string()) + extra_ +
                       "persistence false\n"
                       // Slow subscribers (a control room while its engine works) must
                       // not lose QoS 0 messages to the broker's queue limits.
                       "max_queued_messages 0\nmax_queued_bytes 0\n"
                       "log_dest stderr\nlog_type error\nlog_type warning\n");
        start();
    }
    void start() {
        process_ =
            std::make_unique<Process>(std::vector<std::string>{"/usr/sbin/mosquitto", "-c",
                                                               (dir_ / "mosquitto.conf").string()},
                                      dir_ / "mosquitto.log");
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (!port_open(port_) && std::chrono::steady_clock::now() < give_up)
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    void kill() { process_->kill(SIGKILL); }
    // SIGSTOP: the broker keeps its sockets but reads and answers nothing (kill() ends it).
    void pause() { ::kill(process_->pid(), SIGSTOP); }
    int port() const { return port_; }
    std::string url(bool tls = false) const {
        return std::string(tls ? "mqtts" : "mqtt") + "://127.0.0.1:" + std::to_string(port_);
    }
    std::string log() const { return slurp(dir_ / "mosquitto.log"); }

  private:
    std::filesystem::path dir_;
    int port_;
    std::string extra_;
    std::unique_ptr<Process> process_;
};

}  // namespace fovea::testing
