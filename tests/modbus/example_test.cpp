// docs/examples/modbus-loopback.toml as a user runs it: `fovea run --headless ... --for 3s
// --samples out.csv` against Debian's pymodbus serving 127.0.0.1:1502.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "tests/modbus/peer_process.h"
#include "tests/support/command.h"

namespace fovea {
namespace {

namespace fs = std::filesystem;

bool port_is_free(int port) {
    const int s = ::socket(AF_INET, SOCK_STREAM, 0);
    const int one = 1;
    ::setsockopt(s, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    const bool free = ::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
    ::close(s);
    return free;
}

struct Row {
    double t;
    std::string signal;
    double value;
    std::string unit, quality;
};

std::vector<Row> read_csv(const fs::path& p, std::string& header) {
    std::istringstream in(testing::read_file(p));
    std::getline(in, header);
    std::vector<Row> rows;
    for (std::string line; std::getline(in, line);) {
        std::istringstream f(line);
        Row r;
        std::string t, v;
        std::getline(f, t, ',');
        std::getline(f, r.signal, ',');
        std::getline(f, v, ',');
        std::getline(f, r.unit, ',');
        std::getline(f, r.quality, ',');
        r.t = std::stod(t);
        r.value = std::stod(v);
        rows.push_back(r);
    }
    return rows;
}

TEST(ModbusExample, RunHeadlessRecordsWhatAPymodbusServerServes) {
    fs::path project = fs::path(FOVEA_SOURCE_DIR) / "docs/examples/modbus-loopback.toml";
    std::unique_ptr<testing::PymodbusServer> server;
    if (port_is_free(1502)) {
        server = testing::PymodbusServer::tcp(1502);  // the example, verbatim
    } else {
        // Something else holds 1502 on this machine: the same file with only the port changed.
        server = testing::PymodbusServer::tcp(0);
        ASSERT_TRUE(server);
        std::string text = testing::read_file(project);
        text.replace(text.find("port = 1502"), 11, "port = " + std::to_string(server->port()));
        project = testing::scratch_dir() / "modbus-loopback.toml";
        std::ofstream(project) << text;
        fs::copy_file(fs::path(FOVEA_SOURCE_DIR) / "docs/examples/modbus-plant.svg",
                      testing::scratch_dir() / "modbus-plant.svg",
                      fs::copy_options::overwrite_existing);  // its backdrop, beside it
    }
    ASSERT_TRUE(server) << "python3-pymodbus server did not start";
    const fs::path csv = testing::scratch_dir() / "out.csv";
    const auto [exit_code, output] =
        fovea::testing::run_command(std::string(FOVEA_BIN) + " run --headless " + project.string() +
                                    " --for 3s --samples " + csv.string());
    ASSERT_EQ(exit_code, 0) << output;
    EXPECT_NE(output.find("source 'loopback': "), std::string::npos) << output;

    std::string header;
    const auto rows = read_csv(csv, header);
    EXPECT_EQ(header, "time,signal,value,unit,quality");
    std::map<std::string, double> expected{{"hf", 12.5}, {"ir0", -123.4}, {"coil0", 1}};
    for (int i = 0; i < 10; ++i) expected["hr" + std::to_string(i)] = 100 + 11 * i;
    std::map<std::string, int> count;
    std::map<std::string, double> last_t;
    for (const Row& r : rows) {
        ASSERT_TRUE(expected.contains(r.signal)) << r.signal;
        EXPECT_EQ(r.quality, "good") << r.signal;
        EXPECT_EQ(r.value, expected[r.signal]) << r.signal;
        EXPECT_GT(r.t, 1.5e9) << "live data is stamped with wall time";
        EXPECT_GE(r.t, last_t[r.signal]) << r.signal;
        last_t[r.signal] = r.t;
        ++count[r.signal];
    }
    EXPECT_EQ(count.size(), expected.size());
    // 3 s at 100 ms is about 30 polls; a loaded machine may manage fewer, never none.
    for (const auto& [signal, n] : count) EXPECT_GE(n, 10) << signal;
}

}  // namespace
}  // namespace fovea
