#include "tests/can/vm/vm_util.h"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace fovea::vmtest {

namespace fs = std::filesystem;
using adapters::can::CanFrame;

Process::Process(std::vector<std::string> argv, const std::string& out_file,
                 const std::string& err_file)
    : argv0_(argv.at(0)) {
    std::fprintf(stderr, "vm: spawn");
    for (const auto& a : argv) std::fprintf(stderr, " %s", a.c_str());
    std::fprintf(stderr, "\n");
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
        const int out = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (out < 0 || err < 0) std::_Exit(126);
        ::dup2(out, 1);
        ::dup2(err, 2);
        const int in = ::open("/dev/null", O_RDONLY);
        if (in >= 0) ::dup2(in, 0);
        std::vector<char*> args;
        for (auto& a : argv) args.push_back(a.data());
        args.push_back(nullptr);
        ::execvp(args[0], args.data());
        std::_Exit(127);
    }
}

Process::~Process() {
    if (running()) {
        signal(SIGKILL);
        wait(10);
    }
}

bool Process::running() {
    if (pid_ < 0 || status_ >= 0) return false;
    int st = 0;
    const int r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        return false;
    }
    return true;
}

void Process::signal(int sig) {
    if (running()) ::kill(pid_, sig);
}

int Process::wait(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (running()) {
        if (std::chrono::steady_clock::now() > end) return -1;
        sleep_s(0.01);
    }
    return status_;
}

int sh(const std::string& command) {
    std::fprintf(stderr, "vm: sh: %s\n", command.c_str());
    const int st = std::system(command.c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void write_text(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

void sleep_s(double seconds) {
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
}

int error_receivers(const std::string& interface) {
    // Lines look like "  vcan0  0000  00000000  ffffffff  ...", one per receiver.
    std::istringstream in(read_text("/proc/net/can/rcvlist_err"));
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        std::istringstream words(line);
        std::string first;
        words >> first;
        if (first == interface) ++n;
    }
    return n;
}

bool wait_for_error_receivers(const std::string& interface, int n, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (error_receivers(interface) < n) {
        if (std::chrono::steady_clock::now() > end) {
            std::fprintf(stderr, "vm: %s has %d error receivers, waited for %d:\n%s\n",
                         interface.c_str(), error_receivers(interface), n,
                         read_text("/proc/net/can/rcvlist_err").c_str());
            return false;
        }
        sleep_s(0.02);
    }
    return true;
}

long long can_frames_transmitted() {
    // " 2503 transmitted frames (TXF)"
    std::istringstream in(read_text("/proc/net/can/stats"));
    std::string line;
    while (std::getline(in, line))
        if (line.find("transmitted frames (TXF)") != std::string::npos)
            return std::atoll(line.c_str());
    return -1;
}

void send_frames(const std::string& interface, const std::vector<CanFrame>& frames) {
    const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) throw std::runtime_error("socket(PF_CAN) failed");
    const int on = 1;
    ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on);
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, interface.c_str(), IFNAMSIZ - 1);
    if (::ioctl(fd, SIOCGIFINDEX, &ifr) != 0) throw std::runtime_error("no interface " + interface);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0)
        throw std::runtime_error("bind failed");
    for (const CanFrame& f : frames) {
        canfd_frame raw{};
        raw.can_id = f.id | (f.extended() ? CAN_EFF_FLAG : 0u) | (f.error() ? CAN_ERR_FLAG : 0u) |
                     (f.remote() ? CAN_RTR_FLAG : 0u);
        raw.len = f.len;
        if (f.flags & CanFrame::kBrs) raw.flags |= CANFD_BRS;
        std::memcpy(raw.data, f.data.data(), f.len);
        const std::size_t size = f.fd() ? CANFD_MTU : CAN_MTU;
        if (::write(fd, &raw, size) != static_cast<ssize_t>(size))
            throw std::runtime_error(std::string("write to ") + interface + ": " +
                                     std::strerror(errno));
    }
    ::close(fd);
}

std::vector<CsvSample> read_samples_csv(const std::string& path) {
    std::vector<CsvSample> out;
    std::istringstream in(read_text(path));
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        // No field of these tests' signals holds a comma or a quote.
        std::vector<std::string> fields;
        std::stringstream s(line);
        std::string field;
        while (std::getline(s, field, ',')) fields.push_back(field);
        if (fields.size() < 5) continue;
        out.push_back({std::atof(fields[0].c_str()), fields[1],
                       std::strtod(fields[2].c_str(), nullptr), fields[4]});
    }
    return out;
}

std::vector<CsvSample> samples_of(const std::vector<CsvSample>& all, const std::string& signal) {
    std::vector<CsvSample> out;
    for (const auto& s : all)
        if (s.signal == signal) out.push_back(s);
    return out;
}

Log read_candump(const std::vector<std::string>& files) {
    Log log;
    for (const auto& file : files) {
        auto reader = adapters::can::open_log(file, adapters::can::LogFormat::Candump);
        if (!reader) throw std::runtime_error(reader.error().str());
        std::vector<CanFrame> batch(256);
        while (std::size_t n = (*reader)->read(batch))
            log.frames.insert(log.frames.end(), batch.begin(),
                              batch.begin() + static_cast<std::ptrdiff_t>(n));
        const auto& s = (*reader)->stats();
        log.stats.records += s.records;
        log.stats.frames += s.frames;
        log.stats.skipped += s.skipped;
        log.stats.malformed += s.malformed;
        if (s.malformed)
            std::fprintf(stderr, "vm: %s:\n%s", file.c_str(),
                         (*reader)->diagnostics().str().c_str());
        std::istringstream in(read_text(file));
        std::string line;
        while (std::getline(in, line))
            if (!line.empty() && line[0] == '#') log.comments.push_back(line.substr(1));
    }
    return log;
}

std::vector<std::string> recording_files(const std::string& dir) {
    std::vector<std::string> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().extension() == ".log") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    return files;
}

std::size_t recorded_frames(const std::string& dir) {
    std::size_t n = 0;
    for (const auto& file : recording_files(dir)) {
        std::istringstream in(read_text(file));
        std::string line;
        while (std::getline(in, line))
            if (!line.empty() && line[0] == '(') ++n;
    }
    return n;
}

std::string describe(const CanFrame& f) {
    char text[64];
    std::snprintf(text, sizeof text, "t=%lld.%06lld id=%X flags=%u len=%u data=",
                  static_cast<long long>(f.t_ns / 1000000000),
                  static_cast<long long>(f.t_ns % 1000000000 / 1000), f.id, f.flags, f.len);
    std::string out = text;
    for (int i = 0; i < f.len; ++i) {
        std::snprintf(text, sizeof text, "%02X", f.data[i]);
        out += text;
    }
    return out;
}

bool same_frame(const CanFrame& a, const CanFrame& b) {
    return a.t_ns / 1000 == b.t_ns / 1000 && a.id == b.id && a.flags == b.flags && a.len == b.len &&
           (a.remote() || std::equal(a.data.begin(), a.data.begin() + a.len, b.data.begin()));
}

}  // namespace fovea::vmtest
