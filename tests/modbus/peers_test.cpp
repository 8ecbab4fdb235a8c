// The poller against real peers nobody here wrote: Debian's pymodbus as a TCP server and
// as an RTU server on a socat pty pair, with mbpoll reading the same registers as an
// independent client.

#include "adapters/modbus/modbus_source.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "tests/modbus/peer_process.h"
#include "tests/modbus/test_support.h"

namespace fovea::adapters::modbus {
namespace {

using models::Quality;
using models::QualityReason;
using testing::CollectingSink;
using testing::point;
using namespace std::chrono_literals;

// The server's map (tests/modbus/peers/pymodbus_server.py), as the poller reads it.
std::vector<PointConfig> server_map() {
    std::vector<PointConfig> p;
    for (int i = 0; i < 10; ++i) p.push_back(point("hr" + std::to_string(i), i, Table::Holding, i));
    p.push_back(point("hf", 10, Table::Holding, 10, DataType::Float32));
    p.push_back(point("hi32", 11, Table::Holding, 12, DataType::Int32));
    p.push_back(point("ir0", 12, Table::Input, 0, DataType::Int16));
    p.back().scale = 0.1;
    for (int i = 1; i < 4; ++i)
        p.push_back(point("ir" + std::to_string(i), 12 + i, Table::Input, i));
    for (int i = 0; i < 4; ++i)
        p.push_back(point("coil" + std::to_string(i), 16 + i, Table::Coil, i, DataType::Bool));
    for (int i = 0; i < 4; ++i)
        p.push_back(
            point("di" + std::to_string(i), 20 + i, Table::DiscreteInput, i, DataType::Bool));
    return p;
}
constexpr std::size_t kMapSize = 24;

// Latest Good value of every signal 0..n-1, once each has one.
std::vector<double> latest_good(const CollectingSink& sink, std::size_t n) {
    std::vector<double> v(n, std::nan(""));
    for (const auto& s : sink.samples())
        if (s.quality.is_good() && s.signal < n) v[s.signal] = s.value;
    return v;
}

bool all_good(const std::vector<models::Sample>& samples, std::size_t n) {
    std::vector<bool> seen(n, false);
    std::size_t count = 0;
    for (const auto& s : samples)
        if (s.quality.is_good() && s.signal < n && !seen[s.signal]) seen[s.signal] = true, ++count;
    return count == n;
}

// What mbpoll reads from the same server, in the poller's signal order.
std::vector<double> mbpoll_view(const std::string& target) {
    std::vector<double> v(kMapSize, std::nan(""));
    const auto hr = testing::mbpoll(target + " -t 4 -r 0 -c 10");
    for (int i = 0; i < 10; ++i)
        if (hr.contains(i)) v[i] = hr.at(i);
    if (auto f = testing::mbpoll(target + " -t 4:float -B -r 10 -c 1"); f.contains(10))
        v[10] = f.at(10);
    if (auto n = testing::mbpoll(target + " -t 4:int -B -r 12 -c 1"); n.contains(12))
        v[11] = n.at(12);
    const auto ir = testing::mbpoll(target + " -t 3 -r 0 -c 4", /*use_signed=*/true);
    if (ir.contains(0)) v[12] = ir.at(0) * 0.1;
    for (int i = 1; i < 4; ++i)
        if (ir.contains(i)) v[12 + i] = ir.at(i);
    const auto co = testing::mbpoll(target + " -t 0 -r 0 -c 4");
    const auto di = testing::mbpoll(target + " -t 1 -r 0 -c 4");
    for (int i = 0; i < 4; ++i) {
        if (co.contains(i)) v[16 + i] = co.at(i);
        if (di.contains(i)) v[20 + i] = di.at(i);
    }
    return v;
}

void expect_same(const std::vector<double>& ours, const std::vector<double>& theirs,
                 const std::vector<PointConfig>& map) {
    ASSERT_EQ(ours.size(), theirs.size());
    for (std::size_t i = 0; i < ours.size(); ++i) {
        EXPECT_FALSE(std::isnan(theirs[i])) << map[i].signal << ": mbpoll read nothing";
        EXPECT_NEAR(ours[i], theirs[i], 1e-9) << map[i].signal;
    }
    // And the values are the ones the server was told to serve.
    EXPECT_EQ(ours[3], 133);
    EXPECT_EQ(ours[10], 12.5);
    EXPECT_EQ(ours[11], -123456);
    EXPECT_NEAR(ours[12], -123.4, 1e-9);
    EXPECT_EQ(ours[16], 1);
    EXPECT_EQ(ours[17], 0);
}

TEST(ModbusPeers, TcpValuesAgreeWithMbpollAgainstPymodbus) {
    auto server = testing::PymodbusServer::tcp(0);
    ASSERT_TRUE(server) << "python3-pymodbus server did not start";
    auto line = testing::tcp_line(server->port(), server_map(), 50'000'000);
    line.devices[0].response_timeout_ns = 1'000'000'000;
    ModbusSource source(line);
    CollectingSink sink;
    source.start(sink);
    ASSERT_TRUE(sink.wait_for([](const auto& s) { return all_good(s, kMapSize); }, 20s));
    source.stop();
    EXPECT_EQ(source.stats().ok, source.stats().polls);
    expect_same(latest_good(sink, kMapSize),
                mbpoll_view("-m tcp -p " + std::to_string(server->port()) + " 127.0.0.1"),
                server_map());
}

TEST(ModbusPeers, TcpServerKilledAndRestartedGoesBadThenGood) {
    auto server = testing::PymodbusServer::tcp(0);
    ASSERT_TRUE(server);
    const int port = server->port();
    auto line = testing::tcp_line(port, {point("counter", 0, Table::Holding, 20)}, 50'000'000);
    line.devices[0].response_timeout_ns = 1'000'000'000;
    ModbusSource source(line);
    CollectingSink sink;
    source.start(sink);
    ASSERT_TRUE(sink.wait_for([](const auto& s) { return testing::count_good(s, 0) >= 3; }, 20s));
    server->kill();
    ASSERT_TRUE(sink.wait_for([](const auto& s) {
        return testing::has_quality(s, 0, Quality::bad(QualityReason::NoCommunication));
    }));
    server = testing::PymodbusServer::tcp(port);  // same port: the device came back
    ASSERT_TRUE(server);
    const std::size_t bad_seen = sink.samples().size();
    ASSERT_TRUE(sink.wait_for([&](const auto& s) { return s.size() > bad_seen + 3; }, 20s));
    source.stop();
    const auto samples = sink.of(0);
    // Good, Good, ..., Bad/no_communication (once), then Good again; the counter restarted.
    std::size_t bad = 0, first_bad = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        if (samples[i].quality.is_bad()) {
            if (bad++ == 0) first_bad = i;
            EXPECT_EQ(samples[i].quality, Quality::bad(QualityReason::NoCommunication));
        }
    }
    EXPECT_EQ(bad, 1u);
    ASSERT_GE(first_bad, 3u);
    for (std::size_t i = first_bad + 1; i < samples.size(); ++i)
        EXPECT_TRUE(samples[i].quality.is_good());
    EXPECT_LT(samples[first_bad + 1].value, samples[first_bad - 1].value + 1000);
    EXPECT_GE(source.stats().connects, 2u);
    EXPECT_GE(source.stats().link_losses + source.stats().connect_failures, 1u);
}

LineConfig rtu_line(const std::string& pty, std::vector<PointConfig> points,
                    std::int64_t period_ns) {
    LineConfig line;
    line.name = "rtu";
    line.transport = Transport::Rtu;
    line.serial = pty;
    line.baud = 19200;
    line.parity = 'N';  // pyserial cannot set parity on a pty
    DeviceConfig d;
    d.name = "rtu1";
    d.unit_id = 1;
    d.response_timeout_ns = 500'000'000;
    d.byte_timeout_ns = 50'000'000;
    d.uncertain_after = 2;
    d.bad_after = 3;
    d.backoff_min_ns = 100'000'000;
    d.backoff_max_ns = 400'000'000;
    d.polls.push_back({"fast", period_ns, std::move(points)});
    line.devices.push_back(std::move(d));
    return line;
}

TEST(ModbusPeers, RtuOverAPtyPairAgreesWithMbpoll) {
    testing::PtyPair pty;
    ASSERT_TRUE(pty.ok()) << "socat did not make a pty pair";
    auto server = testing::PymodbusServer::rtu(pty.a());
    ASSERT_TRUE(server);
    ModbusSource source(rtu_line(pty.b(), server_map(), 100'000'000));
    CollectingSink sink;
    source.start(sink);
    ASSERT_TRUE(sink.wait_for([](const auto& s) { return all_good(s, kMapSize); }, 20s));
    source.stop();  // the pty is free again for mbpoll
    EXPECT_EQ(source.stats().ok, source.stats().polls);
    expect_same(latest_good(sink, kMapSize), mbpoll_view("-m rtu -b 19200 -P none " + pty.b()),
                server_map());
}

// The serial case a late reply really desynchronises: RTU has no transaction id, and the
// late answer to the slow block (5000, 5001) is a valid frame of the same shape as the
// answer to the fast one (100, 111). Only draining the line after the timeout keeps it
// from being taken for the next reply.
TEST(ModbusPeers, RtuSlowServerTimesOutAndTheLateReplyIsDrainedNotDecoded) {
    testing::PtyPair pty;
    ASSERT_TRUE(pty.ok());
    auto server = testing::PymodbusServer::rtu(pty.a(), {"--slow", "0.4"});
    ASSERT_TRUE(server);
    LineConfig line =
        rtu_line(pty.b(), {point("a0", 0, Table::Holding, 0), point("a1", 1, Table::Holding, 1)},
                 100'000'000);
    line.devices[0].response_timeout_ns = 150'000'000;
    line.devices[0].polls.push_back(
        {"slow",
         300'000'000,
         {point("s0", 2, Table::Holding, 100), point("s1", 3, Table::Holding, 101)}});
    ModbusSource source(line);
    CollectingSink sink;
    source.start(sink);
    ASSERT_TRUE(sink.wait_for(
        [&](const auto& s) {
            return source.stats().timeouts >= 3 && testing::count_good(s, 0) >= 10 &&
                   testing::has_quality(s, 2, Quality::bad(QualityReason::NoCommunication));
        },
        30s));
    source.stop();
    const ModbusStats st = source.stats();
    EXPECT_GT(st.bytes_discarded, 0u) << "the late replies were read off the line and dropped";
    for (const auto& s : sink.samples()) {
        if (s.quality.is_good() && s.signal < 2) {
            EXPECT_EQ(s.value, s.signal == 0 ? 100 : 111);
        }
        EXPECT_FALSE(s.signal >= 2 && s.quality.is_good())
            << "a reply later than the timeout is never used";
    }
    EXPECT_TRUE(
        testing::has_quality(sink.samples(), 2, Quality::uncertain(QualityReason::LastUsable)));
}

// Modbus over serial line V1.02 §6.2.2: CRC-16, polynomial 0xA001 reflected, low byte first.
std::vector<std::uint8_t> with_crc(std::vector<std::uint8_t> frame) {
    std::uint16_t crc = 0xFFFF;
    for (std::uint8_t b : frame) {
        crc ^= b;
        for (int i = 0; i < 8; ++i)
            crc = (crc & 1) ? static_cast<std::uint16_t>((crc >> 1) ^ 0xA001) : crc >> 1;
    }
    frame.push_back(static_cast<std::uint8_t>(crc & 0xFF));
    frame.push_back(static_cast<std::uint8_t>(crc >> 8));
    return frame;
}

// A reply to "read 2 holding registers from `address`" holding address+5000, address+5001
// for the slow block at 100 and 100, 111 for the block at 0.
std::vector<std::uint8_t> rtu_reply(int address) {
    const int v0 = address == 100 ? 5000 : 100, v1 = address == 100 ? 5001 : 111;
    return with_crc({1, 3, 4, static_cast<std::uint8_t>(v0 >> 8),
                     static_cast<std::uint8_t>(v0 & 0xFF), static_cast<std::uint8_t>(v1 >> 8),
                     static_cast<std::uint8_t>(v1 & 0xFF)});
}

// The late reply arrives after the drain, just before the real one: it has the shape of
// the expected reply and a valid CRC, so only the second reply that follows betrays it.
TEST(ModbusPeers, RtuLateReplyAfterTheDrainIsBetrayedByTheRealOne) {
    testing::PtyPair pty;
    ASSERT_TRUE(pty.ok());
    const int fd = ::open(pty.a().c_str(), O_RDWR | O_NOCTTY);
    ASSERT_GE(fd, 0);
    std::atomic<bool> stop{false};
    std::thread device([&] {
        int late_sent = 0, silent = 0;
        std::vector<std::uint8_t> in;
        while (!stop) {
            pollfd p{fd, POLLIN, 0};
            if (::poll(&p, 1, 20) <= 0) continue;
            std::uint8_t buf[64];
            const ssize_t n = ::read(fd, buf, sizeof buf);
            if (n <= 0) continue;
            in.insert(in.end(), buf, buf + n);
            while (in.size() >= 8) {  // FC 3 requests are 8 bytes
                const int address = (in[2] << 8) | in[3];
                in.erase(in.begin(), in.begin() + 8);
                if (address == 100 && silent == 0) {
                    ++silent;  // the slow block's first request: answered only later
                    continue;
                }
                if (address == 0 && silent == 1 && late_sent == 0) {
                    ++late_sent;
                    const auto late = rtu_reply(100);
                    ::write(fd, late.data(), late.size());
                    std::this_thread::sleep_for(20ms);  // the real answer follows, separately
                }
                const auto reply = rtu_reply(address);
                ::write(fd, reply.data(), reply.size());
            }
        }
    });
    LineConfig line =
        rtu_line(pty.b(),
                 {point("a0", 0, Table::Holding, 0), point("a1", 1, Table::Holding, 1),
                  point("s0", 2, Table::Holding, 100), point("s1", 3, Table::Holding, 101)},
                 50'000'000);
    line.devices[0].response_timeout_ns = 100'000'000;
    ModbusSource source(line);
    CollectingSink sink;
    source.start(sink);
    const bool done = sink.wait_for(
        [](const auto& s) {
            return testing::count_good(s, 0) >= 5 && testing::count_good(s, 2) >= 5;
        },
        20s);
    source.stop();
    stop = true;
    device.join();
    ::close(fd);
    ASSERT_TRUE(done);
    const ModbusStats st = source.stats();
    EXPECT_EQ(st.timeouts, 1u);
    EXPECT_EQ(st.malformed, 1u) << "the late reply was caught";
    for (const auto& s : sink.samples()) {
        if (!s.quality.is_good()) continue;
        const double expected[] = {100, 111, 5000, 5001};
        EXPECT_EQ(s.value, expected[s.signal]) << "signal " << s.signal;
    }
}

}  // namespace
}  // namespace fovea::adapters::modbus
