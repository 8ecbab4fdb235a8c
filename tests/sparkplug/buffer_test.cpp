// Store and forward through Debian's mosquitto: `fovea edge --buffer` against a broker that
// is killed and restarted, an edge killed with kill -9 while it buffers, and a buffer too
// small for the outage. What reached the broker is read by an independent primary host
// (tests/sparkplug/peers/primary_host.py: paho and protobuf) and compared with a direct
// replay of the same log.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <regex>
#include <thread>

#include "tests/sparkplug/fixture.h"

namespace fovea::testing {
namespace {

using namespace std::chrono_literals;

struct Row {
    std::string signal;
    long long t_us;
    double value;
};

// `fovea replay`'s samples of the demo project and `log`, in the engine's order.
std::vector<Row> direct_rows(const std::filesystem::path& log, const std::filesystem::path& d) {
    Process replay({kFovea, "replay", kDemo.string(), "--log", log.string(), "--headless",
                    "--speed", "max", "--samples", (d / "direct.csv").string()},
                   d / "direct.out");
    EXPECT_EQ(replay.wait(), 0) << replay.output();
    std::vector<Row> rows;
    for (const auto& r : csv_rows(d / "direct.csv"))
        rows.push_back(
            {field(r, 1), std::llround(std::stod(field(r, 0)) * 1e6), std::stod(field(r, 2))});
    return rows;
}

// What the primary host kept, in the order it came.
std::vector<Row> host_rows(const nlohmann::json& summary) {
    std::vector<Row> rows;
    for (const auto& s : summary["samples"])
        rows.push_back({s[0].get<std::string>(), s[1].get<long long>() / 1000, s[2].get<double>()});
    return rows;
}

void expect_same(const std::vector<Row>& got, const std::vector<Row>& want, std::size_t n) {
    ASSERT_GE(got.size(), n);
    ASSERT_GE(want.size(), n);
    for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(got[i].signal, want[i].signal) << "sample " << i;
        ASSERT_EQ(got[i].t_us, want[i].t_us) << "sample " << i << " " << got[i].signal;
        ASSERT_NEAR(got[i].value, want[i].value, 1e-9 * (1 + std::fabs(want[i].value)))
            << "sample " << i << " " << got[i].signal;
    }
}

// A number the edge's summary says before `words` ("123 samples acknowledged").
std::uint64_t reported(const std::string& output, const std::string& words) {
    std::smatch m;
    if (!std::regex_search(output, m, std::regex("(\\d+) " + words))) return ~0ull;
    return std::stoull(m[1]);
}

class BufferTest : public ::testing::Test {
  protected:
    std::filesystem::path dir(const std::string& name) {
        const auto d = scratch() / ("buffer-" + name);
        std::filesystem::create_directories(d / "py");
        EXPECT_EQ(std::system(("protoc -I" + (kSource / "adapters/sparkplug").string() +
                               " --python_out=" + (d / "py").string() + " sparkplug_b.proto")
                                  .c_str()),
                  0);
        return d;
    }
    std::unique_ptr<Process> host(const std::filesystem::path& d, const Mosquitto& broker) {
        return std::make_unique<Process>(
            std::vector<std::string>{"/usr/bin/python3",
                                     (kSource / "tests/sparkplug/peers/primary_host.py").string(),
                                     std::to_string(broker.port()), "fleet", "a", "lst",
                                     (d / "py").string(), (d / "host.json").string()},
            d / "host.out");
    }
    nlohmann::json summary(const std::filesystem::path& d, Process& host) {
        EXPECT_TRUE(host.wait_for(60s)) << host.output();
        EXPECT_EQ(host.exit_code(), 0) << host.output();
        return nlohmann::json::parse(slurp(d / "host.json"));
    }
};

// The broker dies for a few seconds mid-replay and comes back on the same port: what the
// edge buffered meanwhile arrives as historical data, and every sample of the log arrives.
TEST_F(BufferTest, BrokerKilledAndRestartedLosesNothing) {
    const auto d = dir("restart");
    Mosquitto broker(d / "broker");
    auto lst = host(d, broker);
    const auto log = demo_log(4, 60);
    Process edge(edge_command(broker.url(), "a",
                              {"--log", log.string(), "--speed", "6", "--primary-host", "lst",
                               "--buffer", (d / "buffer").string(), "--resend-rate", "100"}),
                 d / "edge.out");
    std::this_thread::sleep_for(4s);
    broker.kill();
    std::this_thread::sleep_for(3s);
    broker.start();
    ASSERT_TRUE(edge.wait_for(120s)) << edge.output();
    ASSERT_EQ(edge.exit_code(), 0) << edge.output();
    const auto s = summary(d, *lst);
    const std::string out = edge.output();
    EXPECT_NE(out.find("1 connection losses"), std::string::npos) << out;

    const auto want = direct_rows(log, d);
    auto got = host_rows(s);
    EXPECT_GE(s["births"].get<int>(), 2);
    EXPECT_GT(s["historical"].get<int>(), 1000) << out;
    ASSERT_EQ(got.size(), want.size()) << out;
    // Historical data comes after the live data of the reconnect: in time order per signal,
    // the host's samples are the log's.
    auto by_signal_and_time = [](const Row& a, const Row& b) {
        return std::tie(a.signal, a.t_us) < std::tie(b.signal, b.t_us);
    };
    auto sorted_want = want;
    std::stable_sort(got.begin(), got.end(), by_signal_and_time);
    std::stable_sort(sorted_want.begin(), sorted_want.end(), by_signal_and_time);
    expect_same(got, sorted_want, want.size());
    EXPECT_EQ(reported(out, "samples acknowledged by the broker"), want.size()) << out;
    EXPECT_GT(reported(out, "samples stored"), 0u) << out;
    EXPECT_EQ(reported(out, "samples waiting"), 0u) << out;
    EXPECT_EQ(out.find("LOST"), std::string::npos) << out;
}

// kill -9 while the broker's host is away: what the edge had stored is in its folder, a
// record torn by the crash is cut at the next start and counted, and the next edge on
// the same folder sends the rest: the log's first samples, all of them, in order.
TEST_F(BufferTest, EdgeKilledWhileBufferingSendsItsBufferAfterARestart) {
    const auto d = dir("kill9");
    Mosquitto broker(d / "broker");
    const auto log = demo_log(6, 60);
    const auto buffer = d / "buffer";
    {
        Process edge(edge_command(broker.url(), "a",
                                  {"--log", log.string(), "--speed", "4", "--primary-host", "lst",
                                   "--buffer", buffer.string(), "--wait", "1s"}),
                     d / "edge1.out");
        // Its data starts once it gave up waiting for a birth; two seconds of it buffered.
        ASSERT_TRUE(edge.wait_output("no birth within", 30s)) << edge.output();
        std::this_thread::sleep_for(2s);
        edge.kill(SIGKILL);
    }
    // The crash inside a write: a record's header and the start of its payload.
    std::filesystem::path tail;
    for (const auto& e : std::filesystem::directory_iterator(buffer))
        if (e.path().extension() == ".seg" && (tail.empty() || e.path() > tail)) tail = e.path();
    ASSERT_FALSE(tail.empty());
    {
        std::ofstream out(tail, std::ios::binary | std::ios::app);
        const char torn[] = {'\x40', 0, 0, 0, 9, 9, 9, 9, 1, 0, 0, 0, 7, 7, 7};
        out.write(torn, sizeof torn);
    }
    std::this_thread::sleep_for(500ms);  // the first edge's will (NDEATH) has gone by
    auto lst = host(d, broker);
    // One frame far later than the log: the restarted edge's own data, told apart by time.
    write_text(d / "late.log", "(0000100000.000000) vcan0 100#7B0C\n");
    Process edge(edge_command(broker.url(), "a",
                              {"--log", (d / "late.log").string(), "--speed", "max",
                               "--primary-host", "lst", "--buffer", buffer.string()}),
                 d / "edge2.out");
    ASSERT_TRUE(edge.wait_for(120s)) << edge.output();
    ASSERT_EQ(edge.exit_code(), 0) << edge.output();
    const auto s = summary(d, *lst);
    const std::string out = edge.output();
    EXPECT_NE(out.find("1 torn records cut (15 bytes)"), std::string::npos) << out;
    const auto recovered = reported(out, "samples found at the start");
    EXPECT_GT(recovered, 1000u) << out;
    EXPECT_EQ(reported(out, "samples waiting"), 0u) << out;

    std::vector<Row> from_log;
    for (const Row& r : host_rows(s))
        if (r.t_us < 100'000'000'000LL) from_log.push_back(r);
    EXPECT_EQ(from_log.size(), recovered) << out;
    expect_same(from_log, direct_rows(log, d), from_log.size());
    EXPECT_EQ(s["repeats"].get<int>(), 0);
}

// A buffer of 64 kB for a whole drive: the oldest segments go, the loss is counted in the
// summary, logged with its time range, and published on the edge's status topic.
TEST_F(BufferTest, ATinyBufferOverflowsAndSaysSo) {
    const auto d = dir("overflow");
    Mosquitto broker(d / "broker");
    const auto log = demo_log(4, 60);
    Process edge(
        edge_command(broker.url(), "a",
                     {"--log", log.string(), "--speed", "15", "--primary-host", "lst", "--buffer",
                      (d / "buffer").string(), "--buffer-size", "64kB", "--wait", "1s"}),
        d / "edge.out");
    ASSERT_TRUE(edge.wait_output("is full: dropped its oldest", 30s)) << edge.output();
    auto lst = host(d, broker);
    ASSERT_TRUE(edge.wait_for(120s)) << edge.output();
    ASSERT_EQ(edge.exit_code(), 0) << edge.output();
    const auto s = summary(d, *lst);
    const std::string out = edge.output();
    const auto lost = reported(out, "samples LOST to a full buffer");
    const auto stored = reported(out, "samples stored");
    const auto resent = reported(out, "samples sent from it");
    ASSERT_NE(lost, ~0ull) << out;
    EXPECT_GT(lost, 0u);
    // Stored is sent or lost (sent from the buffer, or lost when its segment went).
    EXPECT_EQ(stored, resent + lost) << out;
    ASSERT_FALSE(s["status"].empty());
    std::uint64_t published = 0;
    for (const auto& row : s["status"]) {
        const std::string text = row.get<std::string>();
        ASSERT_TRUE(text.starts_with("buffer_overflow,")) << text;
        published += std::stoull(field(text, 4));
        EXPECT_LE(std::stod(field(text, 1)), std::stod(field(text, 2))) << text;
    }
    EXPECT_EQ(published, lost);
    // Nothing the host got was lost twice or made up: fewer samples than the log by the loss.
    EXPECT_EQ(host_rows(s).size() + lost, direct_rows(log, d).size()) << out;
}

// A replay that ends while the broker is away waits for it (--drain-timeout, 30 s by
// default): the broker is down from the start, the replay at full speed goes into the
// buffer and ends, the broker comes back, and every sample of the log arrives before the
// edge exits.
TEST_F(BufferTest, AReplayThatEndsWhileTheBrokerIsAwayWaitsForItAndSendsTheBacklog) {
    const auto d = dir("drain");
    Mosquitto broker(d / "broker");
    broker.kill();
    const auto log = demo_log(4, 60);
    Process edge(
        edge_command(broker.url(), "a",
                     {"--log", log.string(), "--speed", "max", "--primary-host", "lst", "--buffer",
                      (d / "buffer").string(), "--wait", "1s", "--resend-rate", "1000"}),
        d / "edge.out");
    ASSERT_TRUE(edge.wait_output("no birth within", 30s)) << edge.output();
    std::this_thread::sleep_for(3s);  // the replay at full speed has ended meanwhile
    ASSERT_FALSE(edge.wait_for(100ms)) << "the edge did not wait for the broker\n" << edge.output();
    broker.start();
    auto lst = host(d, broker);
    ASSERT_TRUE(edge.wait_for(120s)) << edge.output();
    ASSERT_EQ(edge.exit_code(), 0) << edge.output();
    const auto s = summary(d, *lst);
    const std::string out = edge.output();
    EXPECT_EQ(out.find("gave up"), std::string::npos) << out;
    EXPECT_EQ(reported(out, "samples waiting"), 0u) << out;
    const auto want = direct_rows(log, d);
    auto got = host_rows(s);
    ASSERT_EQ(got.size(), want.size()) << out;
    auto by_signal_and_time = [](const Row& a, const Row& b) {
        return std::tie(a.signal, a.t_us) < std::tie(b.signal, b.t_us);
    };
    auto sorted_want = want;
    std::stable_sort(got.begin(), got.end(), by_signal_and_time);
    std::stable_sort(sorted_want.begin(), sorted_want.end(), by_signal_and_time);
    expect_same(got, sorted_want, want.size());
}

// A broker that stays away past --drain-timeout: the edge exits and says how much its
// buffer keeps for the next start.
TEST_F(BufferTest, ABrokerAwayPastTheDrainTimeoutLeavesTheBacklogOnDiskAndSaysSo) {
    const auto d = dir("drain-timeout");
    Mosquitto broker(d / "broker");
    broker.kill();
    Process edge(edge_command(broker.url(), "a",
                              {"--log", demo_log(4, 60).string(), "--speed", "max", "--buffer",
                               (d / "buffer").string(), "--wait", "1s", "--drain-timeout", "2s"}),
                 d / "edge.out");
    ASSERT_TRUE(edge.wait_for(120s)) << edge.output();
    EXPECT_EQ(edge.exit_code(), 0) << edge.output();
    const std::string out = edge.output();
    EXPECT_NE(out.find("gave up after waiting 2 s for the broker " + broker.url()),
              std::string::npos)
        << out;
    const auto waiting = reported(out, "samples waiting");
    EXPECT_GT(waiting, 1000u) << out;
    EXPECT_NE(out.find("NDATA with " + std::to_string(waiting) + " samples stay in the buffer " +
                       (d / "buffer").string()),
              std::string::npos)
        << out;
}

// What a user can get wrong is named, before anything is connected.
TEST(BufferOptions, ASizeTooSmallOrAFolderThatCannotBeMadeIsAUsageError) {
    const auto d = scratch() / "buffer-options";
    std::filesystem::create_directories(d);
    Process small(edge_command("mqtt://127.0.0.1:1", "a", {"--buffer-size", "10kB"}),
                  d / "small.out");
    EXPECT_EQ(small.wait(), 2);
    EXPECT_NE(small.output().find("--buffer-size must be a size of at least 64kB"),
              std::string::npos)
        << small.output();
    write_text(d / "file", "x");
    Process folder(edge_command("mqtt://127.0.0.1:1", "a", {"--buffer", (d / "file/b").string()}),
                   d / "folder.out");
    EXPECT_EQ(folder.wait(), 2);
    EXPECT_NE(folder.output().find("cannot create the buffer folder '" + (d / "file/b").string()),
              std::string::npos)
        << folder.output();
}

}  // namespace
}  // namespace fovea::testing
