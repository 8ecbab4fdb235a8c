// Issue #24 item 4, no listening socket in any mode, inside the VM: while `fovea run` is
// live on vcan0 with a Modbus TCP device on loopback (headless, and the window on Qt's
// offscreen platform), `ss -lntup` (iproute2) shows no socket owned by fovea. The same
// `ss -ntp` must show fovea's connection to the device, so the check sees fovea's
// sockets at all.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "tests/can/vm/fovea_run.h"

namespace fovea::vmtest {
namespace {

// A listening TCP socket on 127.0.0.1 (the test's, not fovea's) that accepts and never
// answers: the Modbus device's peer.
class LoopbackListener {
  public:
    LoopbackListener() {
        fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);  // not inherited by fovea
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        socklen_t len = sizeof a;
        if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 && ::listen(fd_, 8) == 0 &&
            ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0)
            port_ = ntohs(a.sin_port);
    }
    ~LoopbackListener() { ::close(fd_); }
    int port() const { return port_; }

  private:
    int fd_ = -1;
    int port_ = 0;
};

// The lines of `ss ARGS` that name process `pid` ("users:(("fovea",pid=N,fd=M))").
std::vector<std::string> ss_lines_of(const std::string& dir, const std::string& args, int pid) {
    const std::string out = dir + "/ss" + args + ".txt";
    EXPECT_EQ(sh("ss " + args + " > " + out + " 2>&1"), 0) << read_text(out);
    std::fprintf(stderr, "vm: ss %s:\n%s", args.c_str(), read_text(out).c_str());
    std::vector<std::string> lines;
    std::istringstream in(read_text(out));
    const std::string owner = "pid=" + std::to_string(pid) + ",";
    for (std::string line; std::getline(in, line);)
        if (line.find(owner) != std::string::npos) lines.push_back(line);
    return lines;
}

void expect_no_listening_socket(const std::string& mode, std::vector<std::string> args) {
    const std::string dir = "/tmp/sockets_" + mode;
    fs::remove_all(dir);
    fs::create_directories(dir);
    ASSERT_EQ(sh("ip link set lo up"), 0);
    LoopbackListener device;
    ASSERT_GT(device.port(), 0);
    const std::string project = dir + "/project.toml";
    write_text(project, "[project]\nname = \"Sockets\"\n\n" + bus_toml("body", "vcan0", false) +
                            "[[device]]\nname = \"plc\"\nkind = \"modbus-tcp\"\nhost = "
                            "\"127.0.0.1\"\nport = " +
                            std::to_string(device.port()) +
                            "\nunit = 1\nresponse_timeout = \"10s\"\n\n[[device.poll]]\n"
                            "name = \"slow\"\nperiod = \"20s\"\n\n[[device.poll.register]]\n"
                            "signal = \"level\"\ntable = \"holding\"\naddress = 0\n"
                            "type = \"uint16\"\n");
    const int baseline = error_receivers("vcan0");
    std::vector<std::string> argv = {fovea_bin(), "run", project};
    argv.insert(argv.end(), args.begin(), args.end());
    Process fovea(argv, dir + "/fovea.out", dir + "/fovea.err");
    ASSERT_TRUE(wait_for_error_receivers("vcan0", baseline + 1)) << read_text(dir + "/fovea.err");
    std::vector<std::string> connected;
    for (int i = 0; i < 300 && connected.empty(); ++i) {
        sleep_s(0.1);
        connected = ss_lines_of(dir, "-ntp", fovea.pid());
    }
    EXPECT_EQ(connected.size(), 1u) << "fovea's connection to the Modbus device";
    if (!connected.empty()) {
        EXPECT_NE(connected[0].find("127.0.0.1:" + std::to_string(device.port())),
                  std::string::npos)
            << connected[0];
    }
    const auto listening = ss_lines_of(dir, "-lntup", fovea.pid());
    EXPECT_TRUE(listening.empty()) << mode << ": fovea listens: " << listening[0];
    soak_row("listening_sockets_" + mode, std::to_string(listening.size()), "0", "sockets",
             listening.empty() && connected.size() == 1);
    EXPECT_TRUE(fovea.running()) << read_text(dir + "/fovea.err");
    fovea.signal(SIGINT);
    fovea.wait(60);
}

TEST(VcanSockets, HeadlessRunListensOnNoSocket) {
    expect_no_listening_socket("headless", {"--headless", "--for", "60s"});
}

TEST(VcanSockets, WindowListensOnNoSocket) {
    setenv("QT_QPA_PLATFORM", "offscreen", 1);
    setenv("XDG_CACHE_HOME", "/tmp/cache", 1);  // fontconfig's cache (the VM has no /var)
    expect_no_listening_socket("window", {});
}

}  // namespace
}  // namespace fovea::vmtest
