// The vcan tests (issue 3, item 7), run inside the throwaway VM by run_vm_tests.sh with
// vcan0 and vcan1 up (MTU 72): fovea itself against can-utils peers nobody here wrote.
// Every test starts fovea, drives the bus, stops fovea with SIGINT as a user would, and
// checks what fovea recorded (candump logs), sampled (--samples CSV) and reported.

#include <gtest/gtest.h>
#include <linux/can/error.h>
#include <signal.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/can/vm/vm_util.h"

namespace fovea::vmtest {
namespace {

namespace fs = std::filesystem;
using adapters::can::CanFrame;

std::string fovea_bin() {
    const char* env = std::getenv("FOVEA_BIN");
    return env ? env : "/fovea/bin/fovea";
}

std::string bus_toml(const std::string& name, const std::string& interface, bool fd,
                     const std::string& extra = "") {
    return "[[bus]]\nname = \"" + name + "\"\nkind = \"socketcan\"\ninterface = \"" + interface +
           "\"\nfd = " + (fd ? "true" : "false") + "\n" + extra + "\n";
}

// One `fovea run --headless` with --record and --samples in a folder of its own.
class FoveaRun {
  public:
    // `project_toml` is the text of the project, or "@/path/to/project.toml".
    FoveaRun(const std::string& test, const std::string& project_toml,
             std::vector<std::string> interfaces, std::vector<std::string> extra_args = {})
        : dir_("/tmp/" + test), interfaces_(std::move(interfaces)) {
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        project_ = dir_ + "/project.toml";
        if (project_toml.rfind('@', 0) == 0)
            project_ = project_toml.substr(1);
        else
            write_text(project_, project_toml);
        for (const auto& i : interfaces_) baseline_[i] = error_receivers(i);
        std::vector<std::string> argv = {fovea_bin(), "run",        "--headless", project(),
                                         "--record",  record_dir(), "--samples",  samples()};
        argv.insert(argv.end(), extra_args.begin(), extra_args.end());
        process_ = std::make_unique<Process>(argv, dir_ + "/fovea.out", dir_ + "/fovea.err");
    }
    ~FoveaRun() {
        if (process_->running()) stop();
    }

    // Every bus's socket is bound (and so sees every frame from now on).
    ::testing::AssertionResult wait_ready() {
        for (const auto& i : interfaces_)
            if (!wait_for_error_receivers(i, baseline_[i] + 1))
                return ::testing::AssertionFailure()
                       << "fovea did not bind " << i << "; its stderr:\n"
                       << err();
        return ::testing::AssertionSuccess();
    }
    // Waits until the recording holds `n` frames, or nothing new arrived for `quiet_s`.
    std::size_t wait_recorded(std::size_t n, double quiet_s = 3.0, double timeout_s = 60) {
        std::size_t seen = 0;
        double quiet = 0, waited = 0;
        while (waited < timeout_s) {
            const std::size_t now = recorded_frames(record_dir());
            if (now >= n) return now;
            quiet = now == seen ? quiet + 0.1 : 0;
            seen = now;
            if (quiet >= quiet_s) break;
            sleep_s(0.1);
            waited += 0.1;
        }
        return seen;
    }
    int stop() {
        process_->signal(SIGINT);
        return wait_exit();
    }
    int wait_exit(double timeout_s = 60) {
        const int rc = process_->wait(timeout_s);
        std::fprintf(stderr, "vm: fovea exited with %d; stderr:\n%s", rc, err().c_str());
        // Every sample a bus delivered reached the process model.
        EXPECT_NE(err().find("queue dropped 0, out of order 0, unknown 0"), std::string::npos);
        return rc;
    }

    const std::string& project() const { return project_; }
    std::string record_dir() const { return dir_ + "/rec"; }
    std::string samples() const { return dir_ + "/samples.csv"; }
    std::string err() const { return read_text(dir_ + "/fovea.err"); }
    const std::string& dir() const { return dir_; }
    int pid() const { return process_->pid(); }
    // The recording files of one bus (named <bus>-<time>.log).
    std::vector<std::string> recording(const std::string& bus) const {
        std::vector<std::string> out;
        for (const auto& f : recording_files(record_dir()))
            if (fs::path(f).filename().string().rfind(bus + "-", 0) == 0) out.push_back(f);
        return out;
    }

  private:
    std::string dir_;
    std::string project_;
    std::vector<std::string> interfaces_;
    std::map<std::string, int> baseline_;
    std::unique_ptr<Process> process_;
};

// A peer process (can-utils) with its output in `dir`.
std::unique_ptr<Process> peer(const std::string& dir, const std::string& name,
                              std::vector<std::string> argv) {
    return std::make_unique<Process>(std::move(argv), dir + "/" + name + ".out",
                                     dir + "/" + name + ".err");
}

// candump -L of everything on `interface`, error frames included, beside fovea.
struct Candump {
    std::unique_ptr<Process> process;
    std::string log;
};
Candump candump(const std::string& dir, const std::string& interface) {
    // candump -L writes the log to stdout; a filter with an error mask adds error frames.
    const std::string log = dir + "/candump-" + interface + ".log";
    return {std::make_unique<Process>(std::vector<std::string>{"candump", "-L", "-r", "16000000",
                                                               interface + ",0:0,#FFFFFFFF"},
                                      log, dir + "/candump-" + interface + ".err"),
            log};
}

// candump may still be reading its queue (it writes through stdio, slower than fovea):
// stop it once its log has not grown for a second, so it has read everything.
void stop_candump(Candump& c) {
    std::uintmax_t size = 0;
    for (int quiet = 0, waited = 0; quiet < 10 && waited < 600; ++waited) {
        sleep_s(0.1);
        std::error_code ec;
        const auto now = fs::file_size(c.log, ec);
        quiet = now == size ? quiet + 1 : 0;
        size = now;
    }
    c.process->signal(SIGINT);
    c.process->wait(10);
}

std::uint64_t sum_of(const std::vector<std::string>& comments, const std::string& what) {
    // "# (1714557600.512000) vcan0 dropped 12 frames (...)"
    std::uint64_t n = 0;
    const std::regex pattern(" " + what + " ([0-9]+) ");
    for (const auto& c : comments) {
        std::smatch m;
        if (std::regex_search(c, m, pattern)) n += std::stoull(m[1]);
    }
    return n;
}

// What fovea's summary says about one bus: "kernel dropped N".
long long summary_number(const std::string& err, const std::string& bus, const std::string& label) {
    const std::regex pattern("bus '" + bus + "': .*" + label + " ([0-9]+)");
    std::smatch m;
    return std::regex_search(err, m, pattern) ? std::stoll(m[1]) : -1;
}

// Fovea's frames must be candump's, in the same order, except exactly `dropped` of them.
void expect_same_frames(const Log& fovea, const Log& reference, std::uint64_t dropped) {
    ASSERT_EQ(fovea.frames.size() + dropped, reference.frames.size())
        << "fovea recorded " << fovea.frames.size() << " frames and counted " << dropped
        << " dropped; candump recorded " << reference.frames.size();
    std::size_t j = 0, mismatches = 0;
    for (std::size_t i = 0; i < fovea.frames.size(); ++i, ++j) {
        while (j < reference.frames.size() && !same_frame(fovea.frames[i], reference.frames[j]) &&
               j - i < dropped)
            ++j;
        if (j >= reference.frames.size() || !same_frame(fovea.frames[i], reference.frames[j])) {
            if (++mismatches <= 5)
                ADD_FAILURE() << "fovea frame " << i << " " << describe(fovea.frames[i])
                              << " is not candump's "
                              << (j < reference.frames.size() ? describe(reference.frames[j])
                                                              : "(end)");
        }
    }
    EXPECT_EQ(mismatches, 0u);
}

// (a) cangen floods the bus at full speed (-g 0; -p 10 polls instead of dropping at the
// sender): fovea's recording holds exactly what candump -l recorded beside it, in the
// same order with the same kernel timestamps, and any frame it lost is counted.
TEST(Vcan, FloodIsRecordedFrameForFrameLikeCandump) {
    const int n = 20000;
    FoveaRun fovea("flood", "[project]\nname = \"flood\"\n" + bus_toml("flood", "vcan0", false),
                   {"vcan0"});
    ASSERT_TRUE(fovea.wait_ready());
    auto reference = candump(fovea.dir(), "vcan0");
    ASSERT_TRUE(wait_for_error_receivers("vcan0", 2));
    auto gen = peer(fovea.dir(), "cangen",
                    {"cangen", "vcan0", "-g", "0", "-p", "10", "-n", std::to_string(n), "-I", "r",
                     "-L", "r", "-D", "r"});
    ASSERT_EQ(gen->wait(240), 0) << read_text(fovea.dir() + "/cangen.err");
    const std::size_t recorded = fovea.wait_recorded(n);
    stop_candump(reference);
    ASSERT_EQ(fovea.stop(), 0);
    std::fprintf(stderr, "vm: flood: fovea recorded %zu of %d frames\n", recorded, n);

    const Log ref = read_candump({fovea.dir() + "/candump-vcan0.log"});
    const Log rec = read_candump(fovea.recording("flood"));
    ASSERT_EQ(ref.frames.size(), static_cast<std::size_t>(n))
        << "candump itself lost frames: no reference";
    EXPECT_EQ(rec.stats.malformed, 0u);
    const std::uint64_t dropped = sum_of(rec.comments, "dropped");
    EXPECT_EQ(static_cast<long long>(dropped),
              summary_number(fovea.err(), "flood", "kernel dropped"))
        << "the recording and the summary disagree on drops";
    expect_same_frames(rec, ref, dropped);
    std::fprintf(stderr, "vm: flood: %llu frames dropped by the kernel for fovea\n",
                 static_cast<unsigned long long>(dropped));
}

// (c) CAN FD: 64-byte frames with bit-rate switch arrive whole and are recorded as
// candump records them ("##1" + 128 hex digits).
TEST(Vcan, FdFramesOf64BytesArriveWhole) {
    const int n = 2000;
    FoveaRun fovea("fd", bus_toml("fd", "vcan0", true), {"vcan0"});
    ASSERT_TRUE(fovea.wait_ready());
    auto reference = candump(fovea.dir(), "vcan0");
    ASSERT_TRUE(wait_for_error_receivers("vcan0", 2));
    auto gen = peer(fovea.dir(), "cangen",
                    {"cangen", "vcan0", "-f", "-b", "-g", "0", "-p", "10", "-n", std::to_string(n),
                     "-L", "64", "-I", "i", "-D", "r"});
    ASSERT_EQ(gen->wait(240), 0) << read_text(fovea.dir() + "/cangen.err");
    fovea.wait_recorded(n);
    stop_candump(reference);
    ASSERT_EQ(fovea.stop(), 0);

    const Log ref = read_candump({fovea.dir() + "/candump-vcan0.log"});
    const Log rec = read_candump(fovea.recording("fd"));
    ASSERT_EQ(ref.frames.size(), static_cast<std::size_t>(n));
    for (const auto& f : ref.frames) {
        ASSERT_TRUE(f.fd()) << describe(f);
        ASSERT_EQ(f.len, 64) << describe(f);
        ASSERT_TRUE(f.flags & CanFrame::kBrs) << describe(f);
    }
    EXPECT_EQ(rec.stats.malformed, 0u);
    expect_same_frames(rec, ref, sum_of(rec.comments, "dropped"));
}

// One CSV line split into fields (RFC 4180 quotes, as fovea writes them).
std::vector<std::string> csv_fields(const std::string& line) {
    std::vector<std::string> out(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"')
            out.back() += '"', ++i;
        else if (c == '"')
            quoted = !quoted;
        else if (c == ',' && !quoted)
            out.emplace_back();
        else
            out.back() += c;
    }
    return out;
}

// `fovea decode` of a log: every (message, signal)'s values in log order.
using DecodedValues = std::map<std::pair<std::string, std::string>, std::vector<double>>;
DecodedValues fovea_decode(const std::string& dir, std::vector<std::string> args,
                           std::size_t* rows) {
    std::vector<std::string> argv = {fovea_bin(), "decode"};
    argv.insert(argv.end(), args.begin(), args.end());
    Process p(argv, dir + "/decode.csv", dir + "/decode.err");
    EXPECT_EQ(p.wait(120), 0) << read_text(dir + "/decode.err");
    DecodedValues out;
    *rows = 0;
    std::istringstream in(read_text(dir + "/decode.csv"));
    std::string line;
    std::getline(in, line);  // time,bus,id,message,signal,value,unit,label
    while (std::getline(in, line)) {
        const auto f = csv_fields(line);
        if (f.size() < 8) continue;
        out[{f[3], f[4]}].push_back(std::strtod(f[5].c_str(), nullptr));
        ++*rows;
    }
    return out;
}

// What fovea decoded live (the samples CSV) equals what `fovea decode` makes of the log
// that was played: for every signal the same values in the same order. Live signal
// names follow bus_signals.h: "signal", "Message.signal" or "bus.Message.signal".
void expect_live_equals_decoded(const std::vector<CsvSample>& samples, const std::string& bus,
                                const DecodedValues& decoded, std::size_t decoded_rows) {
    std::map<std::string, std::vector<double>> live;
    std::size_t live_rows = 0;
    for (const auto& s : samples) {
        if (s.signal == bus + ".bus_state" || s.signal == bus + ".tx_errors" ||
            s.signal == bus + ".rx_errors" || s.signal == bus + ".frames_dropped")
            continue;  // the bus's own health signals
        EXPECT_EQ(s.quality, "good") << s.signal;
        live[s.signal].push_back(s.value);
        ++live_rows;
    }
    EXPECT_EQ(live_rows, decoded_rows);
    std::size_t matched = 0;
    for (const auto& [key, values] : decoded) {
        const auto& [message, signal] = key;
        const std::vector<double>* got = nullptr;
        for (const auto& name :
             {signal, message + "." + signal, bus + "." + message + "." + signal})
            if (auto it = live.find(name); it != live.end()) {
                got = &it->second;
                break;
            }
        if (!got) {
            ADD_FAILURE() << "fovea decoded " << message << "." << signal
                          << " from the log but not live";
            continue;
        }
        ++matched;
        EXPECT_EQ(*got, values) << message << "." << signal;
    }
    EXPECT_EQ(matched, live.size()) << "signals decoded live that the log's decode does not have";
    std::fprintf(stderr, "vm: %zu signals, %zu values decoded live and from the log\n", matched,
                 live_rows);
}

// A copy of a candump log with its time gaps divided by `factor` (canplayer replays at
// the log's pace), every other line unchanged.
void compress_log_time(const std::string& from, const std::string& to, long long factor) {
    std::istringstream in(read_text(from));
    std::ostringstream out;
    std::string line;
    long long first = -1;
    while (std::getline(in, line)) {
        long long sec = 0, usec = 0;
        int used = 0;
        if (std::sscanf(line.c_str(), "(%lld.%lld)%n", &sec, &usec, &used) == 2) {
            const long long t = sec * 1000000 + usec;
            if (first < 0) first = t;
            const long long c = first + (t - first) / factor;
            char stamp[40];
            std::snprintf(stamp, sizeof stamp, "(%010lld.%06lld)", c / 1000000, c % 1000000);
            line = stamp + line.substr(static_cast<std::size_t>(used));
        }
        out << line << '\n';
    }
    write_text(to, out.str());
}

// The frames of two logs agree in identifier, flags and payload, in order (not in time:
// canplayer sends at its own pace).
void expect_same_payloads(const Log& got, const Log& played) {
    ASSERT_EQ(got.frames.size(), played.frames.size());
    for (std::size_t i = 0; i < got.frames.size(); ++i) {
        CanFrame a = got.frames[i], b = played.frames[i];
        a.t_ns = b.t_ns = 0;
        a.bus = b.bus = 0;
        ASSERT_TRUE(same_frame(a, b))
            << "frame " << i << ": " << describe(a) << " vs " << describe(b);
    }
}

// (b) canplayer replays a real NMEA 2000 log (canboat) onto vcan0; fovea decodes it live
// with canboat's DBC, matching by J1939 PGN; the values equal `fovea decode` of the log.
TEST(Vcan, CanplayerLogDecodedLiveEqualsFoveaDecode) {
    FoveaRun fovea("replay",
                   bus_toml("nmea", "vcan0", false,
                            "dbc = \"/fovea/data/canboat__canboat.dbc\"\nj1939 = true"),
                   {"vcan0"});
    const std::string played = fovea.dir() + "/played.log";
    compress_log_time("/fovea/data/canboat__candumpSample3.txt", played,
                      8);  // 17 s of traffic in 2 s
    ASSERT_TRUE(fovea.wait_ready());
    auto player = peer(fovea.dir(), "canplayer", {"canplayer", "-I", played, "vcan0=slcan0"});
    ASSERT_EQ(player->wait(120), 0) << read_text(fovea.dir() + "/canplayer.err");
    const Log log = read_candump({played});
    EXPECT_EQ(fovea.wait_recorded(log.frames.size()), log.frames.size());
    ASSERT_EQ(fovea.stop(), 0);

    expect_same_payloads(read_candump(fovea.recording("nmea")), log);
    std::size_t rows = 0;
    const auto decoded = fovea_decode(
        fovea.dir(), {"--dbc", "/fovea/data/canboat__canboat.dbc", "--j1939", played}, &rows);
    ASSERT_GT(rows, 9000u);
    expect_live_equals_decoded(read_samples_csv(fovea.samples()), "nmea", decoded, rows);
}

// (c, decoded) CAN FD frames of 64 bytes with two 64-bit signals (cantools' foobar.dbc,
// message CanFd, extended id 0x12333): decoded live as `fovea decode` decodes them.
TEST(Vcan, FdFramesOf64BytesDecodeLikeFoveaDecode) {
    FoveaRun fovea("fd-decode",
                   bus_toml("fdbus", "vcan0", true, "dbc = \"/fovea/data/cantools__foobar.dbc\""),
                   {"vcan0"});
    ASSERT_TRUE(fovea.wait_ready());
    auto reference = candump(fovea.dir(), "vcan0");
    ASSERT_TRUE(wait_for_error_receivers("vcan0", 2));
    auto gen = peer(fovea.dir(), "cangen",
                    {"cangen", "vcan0", "-f", "-e", "-I", "12333", "-L", "64", "-D", "r", "-g", "1",
                     "-p", "10", "-n", "500"});
    ASSERT_EQ(gen->wait(120), 0) << read_text(fovea.dir() + "/cangen.err");
    fovea.wait_recorded(500);
    stop_candump(reference);
    ASSERT_EQ(fovea.stop(), 0);

    const Log ref = read_candump({reference.log});
    ASSERT_EQ(ref.frames.size(), 500u);
    EXPECT_TRUE(ref.frames[0].fd() && ref.frames[0].extended() && ref.frames[0].len == 64)
        << describe(ref.frames[0]);
    std::size_t rows = 0;
    const auto decoded = fovea_decode(
        fovea.dir(), {"--dbc", "/fovea/data/cantools__foobar.dbc", reference.log}, &rows);
    EXPECT_EQ(rows, 1000u);  // Fie and Fas of every frame
    expect_live_equals_decoded(read_samples_csv(fovea.samples()), "fdbus", decoded, rows);
}

// Item 6: `fovea run --headless docs/examples/vcan.toml --for 10s --record DIR` records
// what it hears (here: the demo vehicle from `fovea sim`, played by canplayer) and
// decodes it with the demo DBC; it stops by itself after 10 s.
TEST(Vcan, ExampleProjectRecordsAndDecodesTheDemoVehicle) {
    FoveaRun fovea("example", "@/fovea/data/docs/examples/vcan.toml", {"vcan0"}, {"--for", "10s"});
    const std::string demo = fovea.dir() + "/demo.log";
    ASSERT_EQ(sh(fovea_bin() + " sim --for 3s --interface vcan0 --out " + demo), 0);
    ASSERT_TRUE(fovea.wait_ready());
    auto player = peer(fovea.dir(), "canplayer", {"canplayer", "-I", demo});
    ASSERT_EQ(player->wait(120), 0) << read_text(fovea.dir() + "/canplayer.err");
    ASSERT_EQ(fovea.wait_exit(30), 0) << "fovea did not stop by itself after --for 10s";

    const Log log = read_candump({demo});
    const Log rec = read_candump(fovea.recording("vcan"));
    EXPECT_EQ(rec.stats.malformed, 0u);
    expect_same_payloads(rec, log);
    std::size_t rows = 0;
    const auto decoded =
        fovea_decode(fovea.dir(), {"--dbc", "/fovea/data/models/demo/demo.dbc", demo}, &rows);
    ASSERT_GT(rows, 4000u);
    expect_live_equals_decoded(read_samples_csv(fovea.samples()), "vcan", decoded, rows);
    EXPECT_NE(fovea.err().find("recorded " + std::to_string(log.frames.size()) + " frames"),
              std::string::npos);
}

// The quality sequence of one signal in the samples CSV: "good", "bad/no_communication" ...
std::vector<std::string> qualities(const std::vector<CsvSample>& samples) {
    std::vector<std::string> q;
    for (const auto& s : samples)
        if (q.empty() || q.back() != s.quality) q.push_back(s.quality);
    return q;
}

// (d) The link goes down and comes back, then the interface is removed and made again:
// each time the bus's signals turn Bad (no communication) and Good again, and frames
// sent afterwards are received and recorded by the same fovea process.
TEST(Vcan, LinkDownAndUpTurnsSignalsBadThenGoodWithoutRestart) {
    FoveaRun fovea("link", bus_toml("link", "vcan1", true), {"vcan1"});
    ASSERT_TRUE(fovea.wait_ready());
    const int pid = fovea.pid();
    auto frame = [](std::uint32_t id) {
        CanFrame f;
        f.id = id;
        f.len = 2;
        f.data[0] = 0xAB;
        f.data[1] = static_cast<std::uint8_t>(id);
        return std::vector<CanFrame>{f};
    };
    send_frames("vcan1", frame(0x101));
    sleep_s(0.3);
    ASSERT_EQ(sh("ip link set vcan1 down"), 0);
    sleep_s(1.0);
    ASSERT_EQ(sh("ip link set vcan1 up"), 0);
    sleep_s(0.5);
    send_frames("vcan1", frame(0x102));  // the socket stayed bound: no frame is lost
    sleep_s(0.5);
    // Removed and made again: fovea needs a new socket, and binds it when the name returns.
    ASSERT_EQ(sh("ip link del vcan1"), 0);
    sleep_s(1.0);
    ASSERT_EQ(
        sh("ip link add dev vcan1 type vcan && ip link set vcan1 mtu 72 && ip link set up vcan1"),
        0);
    ASSERT_TRUE(wait_for_error_receivers("vcan1", 1, 30)) << "fovea did not bind the new vcan1";
    send_frames("vcan1", frame(0x103));
    EXPECT_EQ(fovea.wait_recorded(3), 3u);
    EXPECT_EQ(fovea.pid(), pid);
    ASSERT_EQ(fovea.stop(), 0);

    const auto samples = read_samples_csv(fovea.samples());
    const auto state = samples_of(samples, "link.bus_state");
    const std::vector<std::string> expected = {"good", "bad/no_communication", "good",
                                               "bad/no_communication", "good"};
    EXPECT_EQ(qualities(state), expected);
    for (const auto& s : state) {
        if (s.quality == "good") {
            EXPECT_EQ(s.value, 0.0);
        }
    }
    EXPECT_EQ(qualities(samples_of(samples, "link.frames_dropped")), expected);
    EXPECT_EQ(summary_number(fovea.err(), "link", "link lost"), 2);

    const Log rec = read_candump(fovea.recording("link"));
    ASSERT_EQ(rec.frames.size(), 3u);
    EXPECT_EQ(rec.frames[0].id, 0x101u);
    EXPECT_EQ(rec.frames[1].id, 0x102u);
    EXPECT_EQ(rec.frames[2].id, 0x103u);
    std::size_t downs = 0, ups = 0;
    for (const auto& c : rec.comments) {
        downs += c.find(" link down (") != std::string::npos;
        ups += c.find(" link up") != std::string::npos;
    }
    EXPECT_EQ(downs, 2u);
    EXPECT_EQ(ups, 3u);  // at start and after each loss
}

CanFrame error_frame(std::uint32_t classes, std::uint8_t crtl, std::uint8_t tx, std::uint8_t rx) {
    CanFrame f;
    f.flags = CanFrame::kError;
    f.id = classes;
    f.len = CAN_ERR_DLC;
    f.data[1] = crtl;
    f.data[6] = tx;
    f.data[7] = rx;
    return f;
}

// (e) Error frames as a controller driver sends them (CAN_ERR_FLAG set): warning,
// passive, bus-off, restarted. Fovea's bus-state signal follows, the counters are kept,
// the recording notes each change, and the error frames themselves are recorded.
TEST(Vcan, ErrorFramesChangeTheBusState) {
    FoveaRun fovea("errors", bus_toml("errs", "vcan0", false), {"vcan0"});
    ASSERT_TRUE(fovea.wait_ready());
    const std::vector<CanFrame> errors = {
        error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_TX_WARNING, 96, 0),
        error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_TX_PASSIVE, 128, 5),
        error_frame(CAN_ERR_PROT | CAN_ERR_ACK, 0, 0, 0),  // no state change
        error_frame(CAN_ERR_BUSOFF, 0, 0, 0),
        error_frame(CAN_ERR_RESTARTED, 0, 0, 0),
    };
    for (const auto& e : errors) {
        send_frames("vcan0", {e});
        sleep_s(0.05);
    }
    EXPECT_EQ(fovea.wait_recorded(errors.size()), errors.size());
    ASSERT_EQ(fovea.stop(), 0);

    const auto samples = read_samples_csv(fovea.samples());
    std::vector<double> states, tx;
    for (const auto& s : samples_of(samples, "errs.bus_state")) states.push_back(s.value);
    for (const auto& s : samples_of(samples, "errs.tx_errors")) tx.push_back(s.value);
    EXPECT_EQ(states, (std::vector<double>{0, 1, 2, 3, 0}));
    EXPECT_EQ(tx, (std::vector<double>{0, 96, 128, 128, 0}));
    EXPECT_NE(fovea.err().find("bus 'errs': 5 frames, 5 error frames, bus state error-active"),
              std::string::npos);

    const Log rec = read_candump(fovea.recording("errs"));
    ASSERT_EQ(rec.frames.size(), errors.size());
    for (std::size_t i = 0; i < errors.size(); ++i) {
        EXPECT_TRUE(rec.frames[i].error());
        EXPECT_EQ(rec.frames[i].id, errors[i].id);
    }
    std::vector<std::string> notes;
    for (const auto& c : rec.comments)
        if (auto at = c.find("bus-state "); at != std::string::npos) notes.push_back(c.substr(at));
    EXPECT_EQ(notes, (std::vector<std::string>{"bus-state error-warning tx-errors 96 rx-errors 0",
                                               "bus-state error-passive tx-errors 128 rx-errors 5",
                                               "bus-state bus-off tx-errors 128 rx-errors 5",
                                               "bus-state error-active tx-errors 0 rx-errors 0"}));
}

// (f) Listen-only: with two buses at once, traffic on both, error frames and a link
// flap, the kernel's count of transmitted CAN frames grows by exactly what the peers
// sent, and candump on each bus sees only the peers' frames.
TEST(Vcan, FoveaTransmitsNothingOnAnyBus) {
    FoveaRun fovea("silent", bus_toml("classic", "vcan0", false) + bus_toml("flex", "vcan1", true),
                   {"vcan0", "vcan1"});
    ASSERT_TRUE(fovea.wait_ready());
    auto dump0 = candump(fovea.dir(), "vcan0");
    auto dump1 = candump(fovea.dir(), "vcan1");
    ASSERT_TRUE(wait_for_error_receivers("vcan0", 2));
    ASSERT_TRUE(wait_for_error_receivers("vcan1", 2));
    const long long before = can_frames_transmitted();
    auto gen0 = peer(fovea.dir(), "cangen0",
                     {"cangen", "vcan0", "-e", "-g", "0", "-p", "10", "-n", "2000"});
    auto gen1 =
        peer(fovea.dir(), "cangen1", {"cangen", "vcan1", "-f", "-g", "1", "-p", "10", "-n", "500"});
    send_frames("vcan0", {error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_RX_WARNING, 0, 97),
                          error_frame(CAN_ERR_PROT, 0, 0, 0),
                          error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE, 0, 0)});
    ASSERT_EQ(gen0->wait(240), 0);
    ASSERT_EQ(gen1->wait(240), 0);
    ASSERT_EQ(sh("ip link set vcan1 down && ip link set vcan1 up"), 0);
    sleep_s(1.0);
    EXPECT_EQ(fovea.wait_recorded(2503), 2503u);
    stop_candump(dump0);
    stop_candump(dump1);
    ASSERT_EQ(fovea.stop(), 0);
    const long long after = can_frames_transmitted();

    EXPECT_EQ(after - before, 2503)
        << "CAN frames transmitted while fovea listened (peers sent 2503)";
    const Log seen0 = read_candump({fovea.dir() + "/candump-vcan0.log"});
    const Log seen1 = read_candump({fovea.dir() + "/candump-vcan1.log"});
    EXPECT_EQ(seen0.frames.size(), 2003u);
    EXPECT_EQ(seen1.frames.size(), 500u);
    const Log classic = read_candump(fovea.recording("classic"));
    const Log flex = read_candump(fovea.recording("flex"));
    expect_same_frames(classic, seen0, sum_of(classic.comments, "dropped"));
    expect_same_frames(flex, seen1, sum_of(flex.comments, "dropped"));
}

}  // namespace
}  // namespace fovea::vmtest
