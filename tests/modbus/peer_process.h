#pragma once
// Real peers for the Modbus tests: Debian's pymodbus as a server (TCP, or RTU on a pty),
// socat making a pty pair, mbpoll as an independent client. Each process is killed (and
// reaped) when its handle goes away.

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/files.h"
#include "tests/support/process.h"

namespace fovea::testing {

// This process's folder for logs, ready files and CSVs; removed when the tests exit.
inline std::filesystem::path scratch_dir() {
    static const TempDir dir("modbus");
    return dir.path();
}

inline bool wait_for_file(const std::filesystem::path& p,
                          std::chrono::seconds limit = std::chrono::seconds(20)) {
    const auto give_up = std::chrono::steady_clock::now() + limit;
    while (!std::filesystem::exists(p)) {
        if (std::chrono::steady_clock::now() > give_up) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
}

// python3-pymodbus serving tests/modbus/peers/pymodbus_server.py's registers.
class PymodbusServer {
  public:
    // TCP on 127.0.0.1:port (0: a free port the kernel picks).
    static std::unique_ptr<PymodbusServer> tcp(int port, std::vector<std::string> extra = {}) {
        std::vector<std::string> args{"--tcp", std::to_string(port)};
        args.insert(args.end(), extra.begin(), extra.end());
        return start(args);
    }
    static std::unique_ptr<PymodbusServer> rtu(const std::string& pty,
                                               std::vector<std::string> extra = {}) {
        std::vector<std::string> args{"--rtu", pty};
        args.insert(args.end(), extra.begin(), extra.end());
        return start(args);
    }
    int port() const { return port_; }
    void kill() { process_->kill(); }
    const std::filesystem::path& log() const { return log_; }

  private:
    static std::unique_ptr<PymodbusServer> start(const std::vector<std::string>& args) {
        static int serial = 0;
        auto s = std::unique_ptr<PymodbusServer>(new PymodbusServer);
        const auto base = scratch_dir() / ("pymodbus_" + std::to_string(++serial));
        s->log_ = base.string() + ".log";
        const auto ready = base.string() + ".ready";
        std::vector<std::string> argv{"/usr/bin/python3",
                                      FOVEA_SOURCE_DIR "/tests/modbus/peers/pymodbus_server.py",
                                      "--ready", ready};
        argv.insert(argv.end(), args.begin(), args.end());
        s->process_ = std::make_unique<Process>(argv, s->log_);
        if (!s->process_->running() || !wait_for_file(ready)) return nullptr;
        std::istringstream in(read_file(ready));
        std::string word;
        in >> word >> s->port_;
        return s;
    }
    PymodbusServer() = default;
    std::unique_ptr<Process> process_;
    std::filesystem::path log_;
    int port_ = 0;
};

// A pair of connected ptys: what one end writes the other reads (a null-modem cable).
class PtyPair {
  public:
    PtyPair() {
        static int serial = 0;
        log_ = scratch_dir() / ("socat_" + std::to_string(++serial) + ".log");
        process_ = std::make_unique<Process>(
            std::vector<std::string>{"socat", "-d", "-d", "pty,raw,echo=0", "pty,raw,echo=0"},
            log_);
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (std::chrono::steady_clock::now() < give_up) {
            // socat's child creates the log: it may not be there yet.
            const std::string text = std::filesystem::exists(log_) ? read_file(log_) : "";
            if (text.find("starting data transfer loop") != std::string::npos) {
                std::size_t at = 0;
                for (std::string* end : {&a_, &b_}) {
                    at = text.find("PTY is ", at);
                    if (at == std::string::npos) break;
                    at += 7;
                    *end = text.substr(at, text.find('\n', at) - at);
                }
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    }
    bool ok() const { return !a_.empty() && !b_.empty(); }
    const std::string& a() const { return a_; }
    const std::string& b() const { return b_; }

  private:
    std::unique_ptr<Process> process_;
    std::filesystem::path log_;
    std::string a_, b_;
};

// Runs mbpoll once and returns reference -> value ("[12]: 	65534 (-2)" gives -2 when
// `use_signed`, else 65534).
inline std::map<int, double> mbpoll(const std::string& args, bool use_signed = false) {
    const std::string cmd = "mbpoll -1 -0 " + args + " 2>&1";
    std::map<int, double> out;
    std::FILE* p = popen(cmd.c_str(), "r");
    if (!p) return out;
    char line[512];
    while (std::fgets(line, sizeof line, p)) {
        int ref = 0;
        double value = 0, signed_value = 0;
        const int n = std::sscanf(line, "[%d]: %lf (%lf)", &ref, &value, &signed_value);
        if (n >= 2) out[ref] = (n == 3 && use_signed) ? signed_value : value;
    }
    pclose(p);
    return out;
}

}  // namespace fovea::testing
