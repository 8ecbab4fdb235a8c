// The poller against a fake TCP server that can lie, stall, hang up or fuzz its replies.

#include "adapters/modbus/modbus_source.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <thread>

#include "tests/modbus/fake_server.h"
#include "tests/modbus/test_support.h"
#include "tests/support/files.h"

namespace fovea::adapters::modbus {
namespace {

using models::Quality;
using models::QualityReason;
using testing::CollectingSink;
using testing::FakeReply;
using testing::FakeRequest;
using testing::FakeServer;
using testing::point;
using testing::tcp_line;
using namespace std::chrono_literals;

constexpr models::SignalId kA = 0, kB = 1;

TEST(ModbusPoller, ReadsEveryTableAndTypeWithCoalescedRequests) {
    FakeServer server;
    server.set_holding(1, 0xFFFF);
    server.set_holding(2, 0xFFFE);
    server.set_holding(3, 0x4148);
    server.set_holding(4, 0x0000);
    std::vector<PointConfig> points{
        point("u16", 0, Table::Holding, 0),
        point("i32", 1, Table::Holding, 1, DataType::Int32),
        point("f32", 2, Table::Holding, 3, DataType::Float32),
        point("i16", 3, Table::Input, 5, DataType::Int16),
        point("coil3", 4, Table::Coil, 3, DataType::Bool),
        point("coil4", 5, Table::Coil, 4, DataType::Bool),
        point("di7", 6, Table::DiscreteInput, 7, DataType::Bool),
        point("di8", 7, Table::DiscreteInput, 8, DataType::Bool),
        point("bit1", 8, Table::Holding, 10, DataType::Bit),
    };
    points[3].scale = 0.1;
    points[8].bit = 1;
    ModbusSource source(tcp_line(server.port(), points));
    CollectingSink sink;
    source.start(sink);
    ASSERT_TRUE(sink.wait_for([](const auto& s) { return testing::count_good(s, 8) >= 3; }));
    source.stop();
    const double expected[] = {
        1000, -2, 12.5, 2000.5, 1, 0, 0, 1, double((FakeServer::holding_value(10) >> 1) & 1)};
    for (models::SignalId id = 0; id < 9; ++id) {
        const auto samples = sink.of(id);
        ASSERT_GE(samples.size(), 3u) << points[id].signal;
        for (const auto& s : samples) {
            EXPECT_TRUE(s.quality.is_good()) << points[id].signal;
            EXPECT_DOUBLE_EQ(s.value, expected[id]) << points[id].signal;
        }
    }
    const ModbusStats st = source.stats();
    EXPECT_EQ(st.ok, st.polls);
    // Holding 0..4 and 10 (a gap), input 5, coils 3..4, discrete 7..8: five requests a cycle.
    EXPECT_EQ(st.polls % 5, 0u);
    EXPECT_EQ(server.writes(), 0u);  // listen-only
}

// Every reply is the right one with one thing wrong; nothing may be decoded from it.
struct Lie {
    const char* name;
    void (*mutate)(std::vector<std::uint8_t>& adu);
};

const Lie kLies[] = {
    {"WrongFunctionEcho", [](auto& adu) { adu[7] = 0x04; }},
    {"ByteCountTooLong",
     [](auto& adu) {
         adu[8] += 2;
         adu.push_back(0);
         adu.push_back(0);
         FakeServer::fix_lengths(adu);
     }},
    {"ByteCountTooShort",
     [](auto& adu) {
         adu[8] -= 2;
         adu.resize(adu.size() - 2);
         FakeServer::fix_lengths(adu);
     }},
    {"ProtocolIdNotZero",
     [](auto& adu) {
         adu[2] = 0x12;
         adu[3] = 0x34;
     }},
    {"WrongTransactionId", [](auto& adu) { adu[1] ^= 0x55; }},
    {"StrayBytesAfterTheReply",
     [](auto& adu) {
         adu.insert(adu.end(), {0xDE, 0xAD, 0xBE, 0xEF});
     }},
    {"ExceptionWithStrayBytes",
     [](auto& adu) {
         adu.resize(10);
         adu[7] |= 0x80;
         adu[8] = 2;
         FakeServer::fix_lengths(adu);
     }},
};

class ModbusLyingDevice : public ::testing::TestWithParam<Lie> {};

TEST_P(ModbusLyingDevice, IsCountedAndMarkedBadNeverDecoded) {
    FakeServer server;
    const Lie lie = GetParam();
    server.set_responder([&](const FakeRequest&, FakeReply r) {
        lie.mutate(r.bytes);
        return r;
    });
    ModbusSource source(tcp_line(
        server.port(), {point("a", kA, Table::Holding, 0), point("b", kB, Table::Holding, 1)}));
    CollectingSink sink;
    source.start(sink);
    ASSERT_TRUE(testing::eventually([&] { return source.stats().polls >= 4; }));
    const auto lied = sink.samples();
    // The device tells the truth again: values resume.
    server.set_responder({});
    ASSERT_TRUE(sink.wait_for([](const auto& s) { return testing::count_good(s, kB) >= 2; }));
    source.stop();
    const ModbusStats st = source.stats();
    EXPECT_GE(st.malformed + st.timeouts, 3u) << lie.name;
    EXPECT_GE(st.malformed, 1u) << lie.name;
    EXPECT_TRUE(testing::has_quality(lied, kA, Quality::bad(QualityReason::DeviceFailure)))
        << lie.name;
    for (const auto& s : lied)
        EXPECT_FALSE(s.quality.is_good()) << lie.name << ": decoded " << s.value;
    for (const auto& s : sink.samples()) {
        if (s.quality.is_good()) {
            EXPECT_EQ(s.value, FakeServer::holding_value(s.signal == kA ? 0 : 1)) << lie.name;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Lies, ModbusLyingDevice, ::testing::ValuesIn(kLies),
                         [](const auto& test) { return std::string(test.param.name); });

FakeReply exception_reply(const FakeReply& correct, std::uint8_t code) {
    FakeReply r = correct;
    r.bytes.resize(9);
    r.bytes[7] |= 0x80;
    r.bytes[8] = code;
    FakeServer::fix_lengths(r.bytes);
    return r;
}

struct ExceptionCase {
    std::uint8_t code;
    Quality quality;
};

class ModbusExceptionReply : public ::testing::TestWithParam<ExceptionCase> {};

TEST_P(ModbusExceptionReply, MapsToItsQualityAndKeepsTheLastValueWhenUncertain) {
    FakeServer server;
    std::atomic<bool> refuse{false};
    const ExceptionCase c = GetParam();
    server.set_responder(
        [&](const FakeRequest&, FakeReply r) { return refuse ? exception_reply(r, c.code) : r; });
    ModbusSource source(tcp_line(server.port(), {point("a", kA, Table::Holding, 0)}));
    CollectingSink sink;
    source.start(sink);
    ASSERT_TRUE(sink.wait_for([](const auto& s) { return testing::count_good(s, kA) >= 1; }));
    refuse = true;
    ASSERT_TRUE(
        sink.wait_for([&](const auto& s) { return testing::has_quality(s, kA, c.quality); }));
    refuse = false;
    ASSERT_TRUE(
        sink.wait_for([](const auto& s) { return !s.empty() && s.back().quality.is_good(); }));
    source.stop();
    const auto samples = sink.of(kA);
    std::size_t published = 0;
    for (const auto& s : samples) {
        if (s.quality.is_good()) continue;
        ++published;
        EXPECT_EQ(s.quality, c.quality);
        if (c.quality.severity == models::Severity::Uncertain) {
            EXPECT_EQ(s.value, FakeServer::holding_value(0));
        } else {
            EXPECT_TRUE(std::isnan(s.value));
        }
    }
    EXPECT_EQ(published, 1u) << "a lasting condition is published once, on the transition";
    EXPECT_GE(source.stats().exception_codes[c.code], 1u);
}

INSTANTIATE_TEST_SUITE_P(
    Codes, ModbusExceptionReply,
    ::testing::Values(ExceptionCase{2, Quality::bad(QualityReason::ConfigurationError)},
                      ExceptionCase{6, Quality::uncertain(QualityReason::Transient)},
                      ExceptionCase{0x0B, Quality::bad(QualityReason::NoCommunication)},
                      ExceptionCase{4, Quality::bad(QualityReason::DeviceFailure)}),
    [](const auto& test) { return "Code" + std::to_string(test.param.code); });

TEST(ModbusPoller, ASlowServerTimesOutAndNoValueIsEverDesynchronised) {
    FakeServer server;
    // Requests 6..15 are answered late (after the client's 200 ms timeout): a client that
    // kept the connection would read each late reply as the answer to its next request.
    server.set_responder([](const FakeRequest& q, FakeReply r) {
        if (q.index >= 6 && q.index < 16) r.delay_ms = 300;
        return r;
    });
    // Registers 0 and 50 are two requests (a gap); their values differ.
    ModbusSource source(tcp_line(
        server.port(), {point("a", kA, Table::Holding, 0), point("b", kB, Table::Holding, 50)}));
    CollectingSink sink;
    source.start(sink);
    ASSERT_TRUE(sink.wait_for(
        [&](const auto& s) {
            return server.requests() > 30 && testing::count_good(s, kA) > 5 &&
                   testing::count_good(s, kB) > 5;
        },
        30s));
    source.stop();
    const ModbusStats st = source.stats();
    EXPECT_GE(st.timeouts, 2u);
    EXPECT_GE(st.connects, 2u) << "each timeout closes the connection";
    const auto all = sink.samples();
    EXPECT_TRUE(testing::has_quality(all, kA, Quality::uncertain(QualityReason::LastUsable)) ||
                testing::has_quality(all, kB, Quality::uncertain(QualityReason::LastUsable)));
    for (const auto& s : all) {
        if (s.quality.is_good()) {
            EXPECT_EQ(s.value, FakeServer::holding_value(s.signal == kA ? 0 : 50));
        }
    }
}

// The response path fuzzed: header and framing bytes flipped, replies cut short,
// stretched with random bytes, replaced by noise, delayed or hung up. Register values are
// never touched (Modbus TCP has no checksum: a changed value in a well-formed reply is
// indistinguishable from the truth), so every Good sample must carry the server's value.
TEST(ModbusPoller, FuzzedRepliesAreCountedAndNeverDecodedWrong) {
    FakeServer server;
    std::mt19937 rng(20240501);
    std::mutex rng_mutex;
    server.set_responder([&](const FakeRequest&, FakeReply r) {
        std::lock_guard lock(rng_mutex);
        auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
        switch (pick(9)) {
            case 0:
            case 1:
            case 2:
                break;  // the truth
            case 3:
                r.bytes[pick(9)] ^= static_cast<std::uint8_t>(1u << pick(8));
                break;
            case 4:
                r.bytes.resize(static_cast<std::size_t>(pick(static_cast<int>(r.bytes.size()))));
                break;
            case 5:
                for (int i = pick(20); i >= 0; --i)
                    r.bytes.push_back(static_cast<std::uint8_t>(rng()));
                break;
            case 6: {
                r.bytes.resize(static_cast<std::size_t>(1 + pick(300)));
                for (auto& b : r.bytes) b = static_cast<std::uint8_t>(rng());
                break;
            }
            case 7:
                r.delay_ms = pick(150);
                break;
            case 8:
                r.close = pick(2) == 0;
                r.silent = !r.close;
                break;
        }
        return r;
    });
    auto line =
        tcp_line(server.port(),
                 {point("a", kA, Table::Holding, 0), point("b", kB, Table::Holding, 1)}, 5'000'000);
    line.devices[0].response_timeout_ns = 100'000'000;
    line.devices[0].byte_timeout_ns = 50'000'000;
    ModbusSource source(line);
    CollectingSink sink;
    source.start(sink);
    ASSERT_TRUE(testing::eventually([&] { return server.requests() >= 300; }, 120s));
    source.stop();
    const ModbusStats st = source.stats();
    EXPECT_EQ(st.polls, st.ok + st.timeouts + st.exceptions + st.malformed + st.link_losses)
        << "every poll counted";
    EXPECT_GT(st.ok, 50u);
    EXPECT_GT(st.malformed, 10u);
    EXPECT_GT(st.timeouts, 5u);
    std::size_t good = 0, bad = 0;
    for (const auto& s : sink.samples()) {
        if (s.quality.is_good()) {
            ++good;
            EXPECT_EQ(s.value, FakeServer::holding_value(s.signal == kA ? 0 : 1));
        } else {
            bad += s.quality.is_bad();
        }
    }
    EXPECT_GT(good, 100u);
    EXPECT_GT(bad, 5u);
}

TEST(ModbusPoller, AKilledServerGoesBadAndValuesResumeWhenItIsBack) {
    FakeServer server;
    ModbusSource source(tcp_line(server.port(), {point("a", kA, Table::Holding, 0)}));
    CollectingSink sink;
    source.start(sink);
    ASSERT_TRUE(sink.wait_for([](const auto& s) { return testing::count_good(s, kA) >= 2; }));
    server.stop();
    ASSERT_TRUE(sink.wait_for([](const auto& s) {
        return testing::has_quality(s, kA, Quality::bad(QualityReason::NoCommunication));
    }));
    EXPECT_EQ(source.status().state, LinkState::Down);
    const std::size_t before = sink.samples().size();
    ASSERT_TRUE(server.start());
    ASSERT_TRUE(sink.wait_for(
        [&](const auto& s) { return s.size() > before + 2 && s.back().quality.is_good(); }));
    source.stop();
    const auto samples = sink.of(kA);
    // Good, then one Bad/no_communication, then Good again with the same value.
    std::size_t bad_at = 0;
    for (std::size_t i = 0; i < samples.size(); ++i)
        if (samples[i].quality.is_bad()) bad_at = i;
    ASSERT_GT(bad_at, 0u);
    EXPECT_TRUE(std::isnan(samples[bad_at].value));
    EXPECT_TRUE(samples.back().quality.is_good());
    EXPECT_EQ(samples.back().value, FakeServer::holding_value(0));
    EXPECT_GE(source.stats().connects, 2u);
}

TEST(ModbusPoller, ARefusedConnectionBacksOffExponentially) {
    int port;
    {
        FakeServer gone;
        port = gone.port();
    }
    ModbusSource source(
        tcp_line(port, {point("a", kA, Table::Holding, 0)}));  // backoff 20 ms .. 200 ms
    CollectingSink sink;
    source.start(sink);
    std::this_thread::sleep_for(1500ms);
    source.stop();
    const ModbusStats st = source.stats();
    // 20 + 40 + 80 + 160 + 200 + 200 ... ms: about ten attempts in 1.5 s, never a tight loop.
    EXPECT_GE(st.connect_failures, 2u);
    EXPECT_LE(st.connect_failures, 14u);
    const auto samples = sink.of(kA);
    ASSERT_EQ(samples.size(), 1u) << "Bad is published once, not once per attempt";
    EXPECT_EQ(samples[0].quality, Quality::bad(QualityReason::NoCommunication));
    EXPECT_NE(source.status().last_error.find("Connection refused"), std::string::npos)
        << source.status().last_error;
}

TEST(ModbusPoller, RefusesSocketsAtOrAboveFdSetSize) {
    rlimit limit{};
    ASSERT_EQ(getrlimit(RLIMIT_NOFILE, &limit), 0);
    if (limit.rlim_cur < 1200 && limit.rlim_max >= 1200) {
        limit.rlim_cur = 1200;
        ASSERT_EQ(setrlimit(RLIMIT_NOFILE, &limit), 0);
    }
    ASSERT_GE(limit.rlim_cur, 1200u) << "the test needs 1200 file descriptors";
    FakeServer server;
    std::vector<int> fillers;
    for (;;) {  // take every descriptor below FD_SETSIZE
        const int fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
        ASSERT_GE(fd, 0);
        fillers.push_back(fd);
        if (fd >= FD_SETSIZE) break;
    }
    ModbusSource source(tcp_line(server.port(), {point("a", kA, Table::Holding, 0)}));
    CollectingSink sink;
    source.start(sink);
    const bool refused = sink.wait_for([](const auto& s) {
        return testing::has_quality(s, kA, Quality::bad(QualityReason::NoCommunication));
    });
    const std::string error = source.status().last_error;
    const std::uint64_t connections = server.connections();
    for (int fd : fillers) ::close(fd);
    EXPECT_TRUE(refused);
    EXPECT_NE(error.find("FD_SETSIZE"), std::string::npos) << error;
    EXPECT_EQ(connections, 0u) << "no socket at or above 1024 ever reached libmodbus";
    // Descriptors free again: the next attempt connects.
    EXPECT_TRUE(sink.wait_for([](const auto& s) { return testing::count_good(s, kA) >= 1; }));
    source.stop();
}

TEST(ModbusPoller, IsReadOnlyByDefaultAndJournalsRefusedWrites) {
    FakeServer server;
    auto line = tcp_line(server.port(), {point("a", kA, Table::Holding, 0)});
    const auto log = std::filesystem::temp_directory_path() /
                     ("fovea_writes_ro_" + std::to_string(getpid()) + ".log");
    std::filesystem::remove(log);
    line.devices[0].write_log = log;
    ModbusSource source(line);
    CollectingSink sink;
    source.start(sink);
    ASSERT_TRUE(sink.wait_for([](const auto& s) { return testing::count_good(s, kA) >= 3; }));
    const auto refused = source.request_write("a", 5, "test:readonly");
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error(), "the register is not marked writable in the project");
    EXPECT_FALSE(source.request_write("nosuch", 5, "test:readonly"));
    const std::size_t before = sink.samples().size();
    ASSERT_TRUE(sink.wait_for([&](const auto& s) { return s.size() > before + 3; }));
    source.stop();
    EXPECT_EQ(server.writes(), 0u);
    const auto records = source.writes();
    ASSERT_EQ(records.size(), 2u);
    EXPECT_EQ(records[0].result, WriteRecord::Result::Refused);
    const std::string text = fovea::testing::read_file(log);
    EXPECT_NE(text.find("signal=a value=5 holding 0 raw=- origin=\"test:readonly\" result=refused"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("signal=nosuch"), std::string::npos) << text;
    std::filesystem::remove(log);
}

// A write journal that cannot be written is said in status(), not only on stderr.
TEST(ModbusPoller, AnUnwritableWriteLogIsTheLastError) {
    FakeServer server;
    auto line = tcp_line(server.port(), {point("a", kA, Table::Holding, 0)});
    line.devices[0].write_log = "/nonexistent/fovea/writes.log";
    ModbusSource source(line);
    CollectingSink sink;
    source.start(sink);
    ASSERT_TRUE(sink.wait_for([](const auto& s) { return testing::count_good(s, kA) >= 1; }));
    EXPECT_FALSE(source.request_write("a", 5, "test:journal"));
    const std::string error = source.status().last_error;
    source.stop();
    EXPECT_EQ(error.rfind("cannot append to the write log '/nonexistent/fovea/writes.log': ", 0),
              0u)
        << error;
    ASSERT_EQ(source.writes().size(), 1u) << "the record is kept in memory";
}

// The journal opens at its first record, after the project was checked: a symbolic link
// put at its path since then is refused with the reason, the file it names stays as it
// was, and the record is kept (in memory and on stderr).
TEST(ModbusWriteLog, ASymbolicLinkPutInItsPlaceAfterLoadingIsRefused) {
    fovea::testing::TempDir dir("write_log_link");
    const auto journal = dir / "writes.log", target = dir / "elsewhere.txt";
    std::ofstream(target) << "keep\n";
    WriteLog log(journal);
    std::filesystem::create_symlink(target, journal);
    log.append(WriteRecord{.device = "plc", .signal = "sp", .value = 1, .origin = "test"});
    EXPECT_EQ(fovea::testing::read_file(target), "keep\n");
    ASSERT_TRUE(log.error());
    EXPECT_EQ(*log.error(), "cannot append to the write log '" + journal.string() +
                                "': it is a symbolic link, which Fovea does not follow for "
                                "its journal");
    EXPECT_EQ(log.records().size(), 1u);
}

TEST(ModbusPoller, WritesAWritableRegisterOnlyWhenAskedAndJournalsIt) {
    FakeServer server;
    auto sp = point("sp", kA, Table::Holding, 20, DataType::Float32);
    sp.writable = true;
    auto valve = point("valve", kB, Table::Coil, 1, DataType::Bool);
    valve.writable = true;
    auto line = tcp_line(server.port(), {sp, valve});
    const auto log = std::filesystem::temp_directory_path() /
                     ("fovea_writes_" + std::to_string(getpid()) + ".log");
    std::filesystem::remove(log);
    line.devices[0].write_log = log;
    ModbusSource source(line);
    CollectingSink sink;
    source.start(sink);
    ASSERT_TRUE(sink.wait_for([](const auto& s) { return testing::count_good(s, kA) >= 2; }));
    EXPECT_EQ(server.writes(), 0u) << "writable alone writes nothing";
    ASSERT_TRUE(source.request_write("sp", 12.5, "test:operator"));
    ASSERT_TRUE(source.request_write("valve", 1, "test:operator"));
    ASSERT_TRUE(sink.wait_for([](const auto& s) {
        bool sp_written = false, valve_written = false;
        for (const auto& x : s) {
            sp_written = sp_written || (x.signal == kA && x.quality.is_good() && x.value == 12.5);
            valve_written =
                valve_written || (x.signal == kB && x.quality.is_good() && x.value == 1);
        }
        return sp_written && valve_written;
    }));
    source.stop();
    EXPECT_EQ(server.writes(), 2u);
    EXPECT_EQ(server.holding(20), 0x4148);
    EXPECT_EQ(server.holding(21), 0x0000);
    const auto records = source.writes();
    ASSERT_EQ(records.size(), 2u);
    EXPECT_EQ(records[0].result, WriteRecord::Result::Written);
    EXPECT_GT(records[0].t_ns, 0);
    const std::string text = fovea::testing::read_file(log);
    EXPECT_NE(
        text.find(
            "device=plc signal=sp value=12.5 holding 20 raw=0x4148,0x0000 origin=\"test:operator\" "
            "result=written"),
        std::string::npos)
        << text;
    EXPECT_NE(text.find("signal=valve value=1 coil 1 raw=0x0001"), std::string::npos) << text;
    std::filesystem::remove(log);
}

}  // namespace
}  // namespace fovea::adapters::modbus
