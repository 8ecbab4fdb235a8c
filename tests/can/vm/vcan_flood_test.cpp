// Issue #24 item 1, the vcan flood inside the VM: cangen floods vcan0 (classic) and vcan1
// (FD) as fast as the VM sends (-g 0; -p 10 polls on ENOBUFS instead of dropping at the
// sender) into a recording `fovea run --headless` of a demo-style project (the demo DBC
// on both buses, alarms, recordings rotated every 4 MB) for 30 minutes times
// FOVEA_SOAK_SCALE (20 s when it is unset: can_vm_tests in make test). candump -L on each
// interface writes into a pipe this test counts as it goes, and each recording file that
// rotation closed is read back and deleted, so 30 minutes fit the VM's RAM filesystems.
// Figures (soak rows): the rate reached, RSS at start and end (goal: growth < 1 %),
// frames recorded against frames candump saw, and the drops the kernel reports.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <thread>

#include "tests/can/vm/fovea_run.h"

namespace fovea::vmtest {
namespace {

double soak_seconds() {
    const char* scale = std::getenv("FOVEA_SOAK_SCALE");
    return scale ? 1800.0 * std::atof(scale) : 20.0;
}

double now_s() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

long long rss_kib(int pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmRSS:", 0) == 0) return std::atoll(line.c_str() + 6);
    return -1;
}

// A field of /proc/PID/smaps_rollup in KiB (AnonHugePages: the part of RSS in transparent
// huge pages, which the kernel's khugepaged makes of 2 MiB regions with a page in use).
long long smaps_kib(int pid, const std::string& field) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/smaps_rollup");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(field + ":", 0) == 0) return std::atoll(line.c_str() + field.size() + 1);
    return -1;
}

// The kernel's own drop counters of an interface (what `ip -s link` prints).
long long link_drops(const std::string& interface) {
    const std::string base = "/sys/class/net/" + interface + "/statistics/";
    return std::atoll(read_text(base + "rx_dropped").c_str()) +
           std::atoll(read_text(base + "tx_dropped").c_str());
}

// candump -L -d on one interface into a pipe: frames, the drops it reports ("DROPCOUNT:
// dropped N CAN frames ...") and the frames whose kernel time is older than one before
// them (as fovea's summary counts "frames out of time order"), counted as they arrive.
class CountingCandump {
  public:
    CountingCandump(const std::string& dir, const std::string& interface)
        : fifo_(dir + "/candump-" + interface + ".fifo") {
        ::mkfifo(fifo_.c_str(), 0600);
        reader_ = std::thread([this] { count(); });
        process_ = std::make_unique<Process>(
            std::vector<std::string>{"candump", "-L", "-d", "-r", "16000000",
                                     interface + ",0:0,#FFFFFFFF"},
            fifo_, dir + "/candump-" + interface + ".err");
    }
    ~CountingCandump() { stop(); }
    // Stops candump once it has read nothing new for a second (its queue is empty).
    void stop() {
        if (!process_) return;
        for (long long seen = -1, waited = 0; frames_ != seen && waited < 600; ++waited) {
            seen = frames_;
            sleep_s(1.0);
        }
        process_->signal(SIGINT);
        process_->wait(10);
        reader_.join();
        process_.reset();
    }
    long long frames() const { return frames_; }
    long long drops() const { return drops_; }
    long long reordered() const { return reordered_; }

  private:
    void count() {
        std::ifstream in(fifo_);
        std::string line;
        while (std::getline(in, line)) {
            if (!line.empty() && line[0] == '(') {
                ++frames_;
                long long sec = 0, usec = 0;
                if (std::sscanf(line.c_str(), "(%lld.%lld)", &sec, &usec) == 2) {
                    const long long t = sec * 1'000'000 + usec;
                    if (t < newest_us_) ++reordered_;
                    newest_us_ = std::max(newest_us_, t);
                }
            }
            long long n = 0;
            if (std::sscanf(line.c_str(), "DROPCOUNT: dropped %lld", &n) == 1) drops_ += n;
        }
    }
    std::string fifo_;
    std::atomic<long long> frames_{0}, drops_{0}, reordered_{0};
    long long newest_us_ = 0;
    std::thread reader_;
    std::unique_ptr<Process> process_;
};

// Reads back and deletes every recording file rotation has closed (all but the newest
// of each bus); `all` takes the open ones too, after fovea exited. The recorder writes
// frames in the order the socket delivered them, with the kernel's time: `reordered`
// counts those older than one before them on their bus.
struct RecordingTally {
    long long frames = 0, malformed = 0, dropped = 0, files = 0, reordered = 0;
    std::map<std::string, std::int64_t> newest;
    void take(const std::string& dir, const std::vector<std::string>& buses, bool all) {
        for (const auto& bus : buses) {
            std::vector<std::string> mine;
            for (const auto& f : recording_files(dir))
                if (fs::path(f).filename().string().rfind(bus + "-", 0) == 0) mine.push_back(f);
            if (!all && !mine.empty()) mine.pop_back();
            for (const auto& f : mine) {
                const Log log = read_candump({f});
                frames += static_cast<long long>(log.frames.size());
                std::int64_t& last = newest.try_emplace(bus, INT64_MIN).first->second;
                for (const auto& frame : log.frames) {
                    if (frame.t_ns < last) ++reordered;
                    last = std::max(last, frame.t_ns);
                }
                malformed += static_cast<long long>(log.stats.malformed);
                dropped += static_cast<long long>(sum_of(log.comments, "dropped"));
                ++files;
                fs::remove(f);
            }
        }
    }
};

// Fovea's summary of one bus: "..., N frames out of time order".
long long summary_reordered(const std::string& err, const std::string& bus) {
    const std::regex pattern("bus '" + bus + "': .* ([0-9]+) frames out of time order");
    std::smatch m;
    return std::regex_search(err, m, pattern) ? std::stoll(m[1]) : -1;
}

std::string flood_project(const std::string& record_dir) {
    const std::string dbc = "dbc = [\"/fovea/data/models/demo/demo.dbc\"]\n";
    return "[project]\nname = \"Flood\"\n\n" + bus_toml("classic", "vcan0", false, dbc) +
           bus_toml("flex", "vcan1", true, dbc) + "[record]\ndir = \"" + record_dir +
           "\"\nflush = \"1s\"\nrotate_size = \"4MB\"\n\n"
           "[[alarm]]\nname = \"CoolantHigh\"\nkind = \"hi\"\nsignal = \"coolant_temp\"\n"
           "limit = 105.0\ndeadband = 2.0\non_delay = \"2s\"\npriority = \"high\"\n"
           "message = \"Coolant temperature high\"\n\n"
           "[[alarm]]\nname = \"RecordingStopped\"\nkind = \"state\"\n"
           "signal = \"classic.recording\"\nlimit = 0\npriority = \"high\"\n"
           "message = \"recording of bus classic stopped\"\n";
}

TEST(VcanFlood, TwoBusesAtFullRateAreRecordedWithoutLossOrGrowth) {
    const double seconds = soak_seconds();
    const std::string dir = "/tmp/flood_soak", rec = dir + "/rec";
    fs::remove_all(dir);
    fs::create_directories(dir);
    write_text(dir + "/project.toml", flood_project(rec));
    const std::vector<std::string> buses = {"classic", "flex"};
    const int base0 = error_receivers("vcan0"), base1 = error_receivers("vcan1");
    Process fovea(
        {fovea_bin(), "run", "--headless", dir + "/project.toml", "--alarms", dir + "/alarms.csv"},
        dir + "/fovea.out", dir + "/fovea.err");
    ASSERT_TRUE(wait_for_error_receivers("vcan0", base0 + 1)) << read_text(dir + "/fovea.err");
    ASSERT_TRUE(wait_for_error_receivers("vcan1", base1 + 1)) << read_text(dir + "/fovea.err");
    CountingCandump dump0(dir, "vcan0"), dump1(dir, "vcan1");
    ASSERT_TRUE(wait_for_error_receivers("vcan0", base0 + 2));
    ASSERT_TRUE(wait_for_error_receivers("vcan1", base1 + 2));
    const long long sent_before = can_frames_transmitted();
    const long long link_before = link_drops("vcan0") + link_drops("vcan1");
    auto gen0 = peer(dir, "cangen0",
                     {"cangen", "vcan0", "-g", "0", "-p", "10", "-I", "r", "-L", "r", "-D", "r"});
    auto gen1 = peer(
        dir, "cangen1",
        {"cangen", "vcan1", "-f", "-b", "-g", "0", "-p", "10", "-I", "r", "-L", "r", "-D", "r"});
    // RSS "at start" once the first tenth has passed (queues, decoder tables and the
    // first recording buffers in place), "at end" just before the floods stop.
    RecordingTally tally;
    const double start = now_s(), warm = std::max(5.0, seconds / 10);
    long long rss_start = -1, rss_middle = -1, rss_end = -1;
    for (long long minute = 1; now_s() - start < seconds;) {
        sleep_s(1.0);
        if (rss_start < 0 && now_s() - start >= warm) rss_start = rss_kib(fovea.pid());
        if (rss_middle < 0 && now_s() - start >= seconds / 2) rss_middle = rss_kib(fovea.pid());
        // The curve, for telling a buffer that fills and levels off from a leak.
        if (now_s() - start >= 60.0 * static_cast<double>(minute))
            std::fprintf(stderr, "vm: flood: %lld s, RSS %lld KiB, %lld KiB in huge pages\n",
                         60 * minute++, rss_kib(fovea.pid()),
                         smaps_kib(fovea.pid(), "AnonHugePages"));
        tally.take(rec, buses, false);
        ASSERT_TRUE(fovea.running()) << read_text(dir + "/fovea.err");
    }
    rss_end = rss_kib(fovea.pid());
    const double flooded = now_s() - start;
    gen0->signal(SIGINT);
    gen1->signal(SIGINT);
    gen0->wait(30);
    gen1->wait(30);
    const long long sent = can_frames_transmitted() - sent_before;
    dump0.stop();
    dump1.stop();
    sleep_s(3.0);  // fovea's own queue: the flush period and more
    fovea.signal(SIGINT);
    ASSERT_EQ(fovea.wait(120), 0) << read_text(dir + "/fovea.err");
    tally.take(rec, buses, true);
    const std::string err = read_text(dir + "/fovea.err");
    std::fprintf(stderr, "vm: flood: fovea's stderr:\n%s", err.c_str());

    const long long seen = dump0.frames() + dump1.frames();
    const long long candump_drops = dump0.drops() + dump1.drops();
    const long long summary_drops = summary_number(err, "classic", "kernel dropped") +
                                    summary_number(err, "flex", "kernel dropped");
    const long long link = link_drops("vcan0") + link_drops("vcan1") - link_before;
    const double growth = 100.0 * static_cast<double>(rss_end - rss_start) / rss_start;
    char text[32];
    std::snprintf(text, sizeof text, "%.0f", flooded);
    soak_row("flood_duration", text, "-", "s", true);
    std::snprintf(text, sizeof text, "%.0f", static_cast<double>(sent) / flooded);
    soak_row("flood_rate", text, "-", "frames/s", true);
    soak_row("flood_frames_sent", std::to_string(sent), "-", "frames", true);
    // What the interfaces dropped (vcan's rx_dropped: netif_rx's backlog full) no socket
    // sees; what a socket's own queue dropped, its reader says. candump is the witness
    // while it keeps up (it saw every frame the interfaces delivered). When its queue
    // overflows, its DROPCOUNT lines fall short of the frames it missed (421 of 69,554
    // in a quiet run at 16.5 k frames/s), so it only bounds the count from below, and
    // the kernel's count of frames sent is the reference for the recording.
    const long long delivered = sent - link;
    const bool candump_kept_up = candump_drops == 0;
    const bool candump_ok = candump_kept_up ? seen == delivered : seen <= delivered - candump_drops;
    soak_row("flood_frames_candump", std::to_string(seen),
             std::to_string(delivered - candump_drops), "frames", candump_ok);
    // Every frame the interfaces delivered is in the recording, except those the kernel
    // dropped for fovea's socket (which fovea's summary reports).
    const long long expected = delivered - tally.dropped;
    soak_row("flood_frames_recorded", std::to_string(tally.frames), std::to_string(expected),
             "frames", tally.frames == expected);
    soak_row("flood_drops_fovea", std::to_string(tally.dropped), std::to_string(summary_drops),
             "frames", tally.dropped == summary_drops);
    soak_row("flood_drops_candump", std::to_string(candump_drops), "-", "frames", true);
    soak_row("flood_drops_link", std::to_string(link), "-", "frames", true);
    // Out of time order: the socket delivered a frame stamped before one it delivered
    // earlier. Fovea counts them per bus on its socket, candump on its own, and the
    // recording keeps fovea's socket's order with the kernel's times: when all three
    // agree the order is the kernel's delivery order (vcan stamps a frame as it queues it
    // to the sending CPU's backlog; a sender moved to the other CPU can have its next
    // frames delivered first), not fovea's live path reordering anything.
    const long long reordered_fovea =
        summary_reordered(err, "classic") + summary_reordered(err, "flex");
    soak_row("flood_reordered_fovea", std::to_string(reordered_fovea), "-", "frames", true);
    soak_row("flood_reordered_recording", std::to_string(tally.reordered),
             std::to_string(reordered_fovea), "frames", tally.reordered == reordered_fovea);
    soak_row("flood_reordered_candump", std::to_string(dump0.reordered() + dump1.reordered()), "-",
             "frames", true);
    soak_row("flood_recording_files", std::to_string(tally.files), "-", "files", true);
    soak_row("flood_malformed_lines", std::to_string(tally.malformed), "0", "lines",
             tally.malformed == 0);
    soak_row("flood_rss_start", std::to_string(rss_start), "-", "KiB", true);
    soak_row("flood_rss_middle", std::to_string(rss_middle), "-", "KiB", true);
    soak_row("flood_rss_end", std::to_string(rss_end), "-", "KiB", true);
    std::snprintf(text, sizeof text, "%.2f", growth);
    // Under a minute the warm-up is most of the run: the growth goal is for soak lengths.
    soak_row("flood_rss_growth", text, "<1", "%", growth < 1.0 || seconds < 60);

    EXPECT_GT(sent, 1000) << "the floods did not run";
    EXPECT_TRUE(candump_ok) << seen << " frames seen by candump, " << candump_drops
                            << " dropped by its socket, " << delivered << " delivered";
    if (candump_kept_up) {
        EXPECT_EQ(tally.frames, seen);  // frames recorded = frames candump saw
    }
    EXPECT_EQ(tally.frames, expected);
    EXPECT_EQ(tally.dropped, summary_drops);
    EXPECT_EQ(tally.malformed, 0);
    EXPECT_EQ(tally.reordered, reordered_fovea);
    EXPECT_NE(err.find("queue dropped 0"), std::string::npos);
    if (seconds >= 60) {
        EXPECT_LT(growth, 1.0);
    }
}

}  // namespace
}  // namespace fovea::vmtest
