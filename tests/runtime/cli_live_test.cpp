// Issue #26 as a user meets it: headless commands on a project whose only source is a
// Modbus device that never delivers (nothing listens on its port, or a socket accepts
// and never answers) wait at most the wall time they were given, say which source
// delivered nothing, and --timeout ends a run that would not end with exit code 1.
// Timing bounds are generous (10 s over what was asked): these machines are shared.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "tests/support/command.h"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Timed {
    fovea::testing::CommandResult result;
    Clock::duration took;
};

Timed fovea_cli(const std::string& args) {
    const auto start = Clock::now();
    auto result = fovea::testing::run_command(std::string(FOVEA_BIN) + " " + args);
    return {std::move(result), Clock::now() - start};
}

const std::string kDemo = std::string(FOVEA_SOURCE_DIR) + "/models/demo/demo.toml";

// A TCP socket on 127.0.0.1 with a port of its own; listening or not.
class LocalPort {
  public:
    explicit LocalPort(bool listen) {
        fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in addr{};
        addr.sin_family = AF_INET;
        addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
        socklen_t size = sizeof addr;
        ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &size);
        port_ = ntohs(addr.sin_port);
        // Listening, the kernel completes the connection and nobody ever reads from it;
        // not listening, a connection is refused.
        if (listen) {
            EXPECT_EQ(::listen(fd_, 8), 0);
        }
    }
    ~LocalPort() { ::close(fd_); }
    int port() const { return port_; }
    int fd() const { return fd_; }

  private:
    int fd_ = -1;
    int port_ = 0;
};

class LiveCli : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("fovea_live_cli_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    // A project whose only source is the Modbus device 'plc' at 127.0.0.1:port.
    std::string plc_project(int port) {
        const fs::path file = dir_ / "plc.toml";
        std::ofstream(file) << "[project]\nname = \"Unreachable PLC\"\n\n"
                               "[[device]]\nname = \"plc\"\nkind = \"modbus-tcp\"\n"
                               "host = \"127.0.0.1\"\nport = "
                            << port
                            << "\nunit = 1\nresponse_timeout = \"200ms\"\n\n"
                               "[[device.poll]]\nname = \"fast\"\nperiod = \"100ms\"\n\n"
                               "[[device.poll.register]]\nsignal = \"level\"\n"
                               "table = \"holding\"\naddress = 0\ntype = \"uint16\"\n\n"
                               "[[group]]\nname = \"tank\"\nsignals = [\"level\"]\n"
                               "levels = [\"led\", \"numeric\"]\n";
        return file.string();
    }
    fs::path dir_;
};

TEST_F(LiveCli, RenderAtOnALiveProjectWaitsThatMuchWallTimeAndNamesTheSilentSource) {
    const LocalPort refused(false);
    const fs::path png = dir_ / "plc.png";
    const auto r = fovea_cli("render " + plc_project(refused.port()) +
                             " --at 2s --size 320x180 --out " + png.string());
    EXPECT_EQ(r.result.exit_code, 0) << r.result.output;
    EXPECT_GE(r.took, 2s) << "--at 2s on a live project is 2 s of wall time";
    EXPECT_LT(r.took, 2s + 10s) << r.result.output;
    EXPECT_NE(r.result.output.find("fovea render: source 'plc' delivered nothing"),
              std::string::npos)
        << r.result.output;
    EXPECT_TRUE(fs::exists(png)) << "rendered with what it had";
}

TEST_F(LiveCli, ADeviceThatAcceptsAndNeverAnswersDeliveredNothingEither) {
    const LocalPort silent(true);
    const auto r = fovea_cli("render " + plc_project(silent.port()) +
                             " --at 2s --size 320x180 --out " + (dir_ / "plc.png").string());
    EXPECT_EQ(r.result.exit_code, 0) << r.result.output;
    EXPECT_LT(r.took, 2s + 10s) << r.result.output;
    EXPECT_NE(r.result.output.find("source 'plc' delivered nothing"), std::string::npos)
        << "polled, but no reply came: " << r.result.output;
}

TEST_F(LiveCli, RunForOnALiveProjectStopsAfterThatWallTime) {
    const LocalPort refused(false);
    const auto r = fovea_cli("run --headless " + plc_project(refused.port()) + " --for 2s");
    EXPECT_EQ(r.result.exit_code, 0) << r.result.output;
    EXPECT_GE(r.took, 2s);
    EXPECT_LT(r.took, 2s + 10s) << r.result.output;
    EXPECT_NE(r.result.output.find("fovea run: source 'plc' delivered nothing"), std::string::npos)
        << r.result.output;
}

TEST_F(LiveCli, RunForOnALiveProjectIsWallTimeAtAnySpeed) {
    const LocalPort refused(false);
    const auto r =
        fovea_cli("run --headless " + plc_project(refused.port()) + " --for 1s --speed max");
    EXPECT_EQ(r.result.exit_code, 0) << r.result.output;
    EXPECT_LT(r.took, 1s + 10s) << "--speed scales simulators only: " << r.result.output;
}

TEST_F(LiveCli, TimeoutEndsARunThatWouldNotEndWithExitOneAndNamesTheWaitingSource) {
    const LocalPort refused(false);
    const auto r = fovea_cli("run --headless " + plc_project(refused.port()) + " --timeout 1s");
    EXPECT_EQ(r.result.exit_code, 1) << r.result.output;
    EXPECT_LT(r.took, 1s + 10s) << r.result.output;
    EXPECT_NE(r.result.output.find(
                  "fovea run: --timeout 1s ran out, still waiting for source 'plc' (down, "
                  "nothing delivered"),
              std::string::npos)
        << r.result.output;
}

TEST_F(LiveCli, TimeoutBeforeTheRenderTimeFailsTheRender) {
    const LocalPort refused(false);
    const fs::path png = dir_ / "late.png";
    const auto r = fovea_cli("render " + plc_project(refused.port()) +
                             " --at 30s --timeout 1s --out " + png.string());
    EXPECT_EQ(r.result.exit_code, 1) << r.result.output;
    EXPECT_LT(r.took, 1s + 10s) << r.result.output;
    EXPECT_NE(r.result.output.find("--timeout 1s ran out, still waiting for source 'plc'"),
              std::string::npos)
        << r.result.output;
    EXPECT_FALSE(fs::exists(png)) << "a run that timed out renders nothing";
}

TEST_F(LiveCli, TimeoutAlsoBoundsASimulatedRun) {
    // 100 s of the demo in real time cannot finish within 1 s.
    const auto r = fovea_cli("run --headless " + kDemo + " --speed 1 --for 100s --timeout 1s");
    EXPECT_EQ(r.result.exit_code, 1) << r.result.output;
    EXPECT_LT(r.took, 1s + 10s) << r.result.output;
    EXPECT_NE(r.result.output.find("still waiting for source 'vehicle' (up, "), std::string::npos)
        << r.result.output;
}

TEST_F(LiveCli, AGenerousTimeoutLetsTheRunFinish) {
    const auto r = fovea_cli("render " + kDemo + " --at 30s --timeout 5min --size 320x180 --out " +
                             (dir_ / "demo.png").string());
    EXPECT_EQ(r.result.exit_code, 0) << r.result.output;
    EXPECT_EQ(r.result.output.find("ran out"), std::string::npos) << r.result.output;
    EXPECT_EQ(r.result.output.find("delivered nothing"), std::string::npos) << r.result.output;
}

TEST_F(LiveCli, CtrlCEndsALiveRunCleanly) {
    // SIGINT goes once the run has started, which the test sees when fovea's Modbus client
    // connects to the listening socket: the Ctrl-C handler is in place by then. (A fixed
    // 1 s delay raced on a loaded machine: the signal came while fovea was still loading
    // and killed it with 130.) --timeout keeps a run that never connects from hanging.
    const LocalPort accepting(true);
    const fs::path pid_file = dir_ / "fovea.pid";
    std::thread interrupter([&] {
        pollfd pending{accepting.fd(), POLLIN, 0};
        if (::poll(&pending, 1, 30'000) != 1) return;  // the exit code below fails the test
        for (int tries = 0; tries < 300; ++tries) {    // the shell writes "PID\n" at once
            std::stringstream pid;
            pid << std::ifstream(pid_file).rdbuf();
            if (pid.str().ends_with('\n')) {
                ::kill(std::stoi(pid.str()), SIGINT);
                return;
            }
            std::this_thread::sleep_for(10ms);
        }
    });
    const auto start = Clock::now();
    const auto r = fovea::testing::run_command(
        "sh -c '" + std::string(FOVEA_BIN) + " run --headless --timeout 60s " +
        plc_project(accepting.port()) + " & echo $! > " + pid_file.string() + "; wait $!'");
    interrupter.join();
    EXPECT_EQ(r.exit_code, 0) << "interrupted, not killed: " << r.output;
    EXPECT_LT(Clock::now() - start, 30s) << r.output;
    EXPECT_NE(r.output.find("fovea: source 'plc': "), std::string::npos)
        << "the summary is printed: " << r.output;
}

}  // namespace
