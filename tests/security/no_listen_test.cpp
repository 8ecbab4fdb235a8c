// Security defaults (issue #24 item 4): Fovea opens no listening socket in any mode. Each
// test starts `fovea` as a user would (a simulated run, the window, a log replay, a
// Modbus client against Debian's pymodbus, a Sparkplug edge and control room on Debian's
// mosquitto) and asks `ss` (iproute2) several times while it runs for listening or
// unconnected sockets of every kind (TCP, UDP, raw, Unix) that belong to its pid. The
// process must still be running after the last look, so the looks saw it at work.

#include <signal.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/modbus/peer_process.h"
#include "tests/sparkplug/peers.h"
#include "tests/support/files.h"
#include "tests/support/process.h"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using fovea::testing::Process;

const std::string kBin = FOVEA_BIN;
const std::string kSource = FOVEA_SOURCE_DIR;
const std::string kDemo = kSource + "/models/demo/demo.toml";

std::string run_text(const std::string& command) {
    std::string out;
    if (FILE* p = ::popen(command.c_str(), "r")) {
        char buf[4096];
        while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
        ::pclose(p);
    }
    return out;
}

// The lines of `ss -Hlnp` (listening TCP, unconnected UDP and raw, listening Unix
// sockets, with their processes) that name `pid`.
std::vector<std::string> listening_sockets_of(pid_t pid) {
    std::istringstream lines(run_text("ss -Hlnp -A all 2>&1"));
    const std::string mark = "pid=" + std::to_string(pid) + ",";
    std::vector<std::string> found;
    for (std::string line; std::getline(lines, line);)
        if (line.find(mark) != std::string::npos) found.push_back(line);
    return found;
}

class NoListeningSocket : public ::testing::Test {
  protected:
    fs::path dir() const { return dir_.path(); }

    // Looks `looks` times, 1 s apart, after a first second of start-up.
    void expect_never_listens(Process& fovea, const fs::path& log, int looks = 4) {
        ASSERT_TRUE(fovea.running());
        std::this_thread::sleep_for(1s);
        for (int i = 0; i < looks; ++i) {
            const auto sockets = listening_sockets_of(fovea.pid());
            EXPECT_TRUE(sockets.empty()) << "fovea listens:\n" << sockets.front();
            std::this_thread::sleep_for(1s);
        }
        // Still at work after the last look (it did not end, or fail, before).
        EXPECT_FALSE(fovea.wait_for(50ms)) << fovea::testing::read_file(log);
    }

  private:
    fovea::testing::TempDir dir_{"no_listen"};
};

TEST_F(NoListeningSocket, ssSeesTheSocketsOfAProcessThatListens) {
    // The check itself: a process that does listen is seen (python3's http.server).
    const fs::path log = dir() / "http.log";
    Process server({"/usr/bin/python3", "-m", "http.server", "--bind", "127.0.0.1",
                    std::to_string(fovea::testing::free_port())},
                   log);
    bool seen = false;
    for (int i = 0; i < 100 && !seen; ++i) {
        seen = !listening_sockets_of(server.pid()).empty();
        std::this_thread::sleep_for(100ms);
    }
    EXPECT_TRUE(seen) << run_text("ss -Hlnp -A all");
}

TEST_F(NoListeningSocket, SimulatedRun) {
    const fs::path log = dir() / "run.log";
    Process fovea({kBin, "run", "--headless", kDemo, "--for", "60s"}, log);
    expect_never_listens(fovea, log);
}

TEST_F(NoListeningSocket, TheWindow) {
    ::setenv("QT_QPA_PLATFORM", "offscreen", 1);
    const fs::path log = dir() / "open.log";
    Process fovea({kBin, "open", kDemo}, log);
    expect_never_listens(fovea, log);
}

TEST_F(NoListeningSocket, LogReplay) {
    const fs::path log = dir() / "replay.log";
    const std::string can_log = (dir() / "demo.log").string();
    ASSERT_EQ(std::system((kBin + " sim --out " + can_log + " --for 120s > /dev/null").c_str()), 0);
    Process fovea({kBin, "replay", kDemo, "--log", can_log, "--headless", "--speed", "1"}, log);
    expect_never_listens(fovea, log);
}

TEST_F(NoListeningSocket, ModbusClient) {
    auto server = fovea::testing::PymodbusServer::tcp(0);
    ASSERT_TRUE(server) << "pymodbus did not start";
    const fs::path project = dir() / "plc.toml";
    std::ofstream(project) << "[project]\nname = \"plc\"\n\n[[device]]\nname = \"plc\"\n"
                              "kind = \"modbus-tcp\"\nhost = \"127.0.0.1\"\nport = "
                           << server->port()
                           << "\nunit = 1\n\n[[device.poll]]\nname = \"fast\"\nperiod = "
                              "\"100ms\"\n\n[[device.poll.register]]\nsignal = \"level\"\n"
                              "table = \"holding\"\naddress = 0\ntype = \"uint16\"\n";
    const fs::path log = dir() / "modbus.log";
    Process fovea({kBin, "run", "--headless", project.string(), "--for", "60s"}, log);
    expect_never_listens(fovea, log);
}

TEST_F(NoListeningSocket, SparkplugEdgeAndControlRoom) {
    fovea::testing::Mosquitto broker(dir() / "broker");
    ASSERT_TRUE(fovea::testing::port_open(broker.port())) << broker.log();
    const std::string url = "mqtt://127.0.0.1:" + std::to_string(broker.port());
    const fs::path edge_log = dir() / "edge.log", room_log = dir() / "room.log";
    Process edge({kBin, "edge", kDemo, "--broker", url, "--group", "g", "--node", "car"}, edge_log);
    const fs::path room = dir() / "room.toml";
    std::ofstream(room) << "[project]\nname = \"room\"\n\n[[bus]]\nname = \"plant\"\n"
                           "kind = \"sparkplug\"\nbroker = \""
                        << url << "\"\ngroup = \"g\"\n";
    Process control_room({kBin, "run", "--headless", room.string(), "--for", "60s"}, room_log);
    expect_never_listens(edge, edge_log);
    EXPECT_TRUE(listening_sockets_of(control_room.pid()).empty());
    EXPECT_FALSE(control_room.wait_for(50ms)) << fovea::testing::read_file(room_log);
}

}  // namespace
