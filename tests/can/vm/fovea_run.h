#pragma once
// What the vcan tests share: one fovea run with --record and --samples, the can-utils
// peers beside it, and the comparisons of what fovea recorded, sampled and decoded with
// what candump recorded and `fovea decode` makes of the same log.

#include <gtest/gtest.h>
#include <linux/can/error.h>
#include <signal.h>
#include <time.h>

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

namespace fs = std::filesystem;
using adapters::can::CanFrame;

inline std::string fovea_bin() {
    const char* env = std::getenv("FOVEA_BIN");
    return env ? env : "/fovea/bin/fovea";
}

inline std::string bus_toml(const std::string& name, const std::string& interface, bool fd,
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
    void kill() {
        process_->signal(SIGKILL);
        process_->wait(30);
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

// A figure for `make soak` (tests/soak/vm_parts.sh reads these lines off the console
// into results.tsv): figure, value, goal, unit, pass.
inline void soak_row(const std::string& figure, const std::string& value, const std::string& goal,
                     const std::string& unit, bool pass) {
    std::fprintf(stderr, "soak-row\t%s\t%s\t%s\t%s\t%s\n", figure.c_str(), value.c_str(),
                 goal.c_str(), unit.c_str(), pass ? "yes" : "no");
}

// A peer process (can-utils) with its output in `dir`.
inline std::unique_ptr<Process> peer(const std::string& dir, const std::string& name,
                                     std::vector<std::string> argv) {
    return std::make_unique<Process>(std::move(argv), dir + "/" + name + ".out",
                                     dir + "/" + name + ".err");
}

// candump -L of everything on `interface`, error frames included, beside fovea.
struct Candump {
    std::unique_ptr<Process> process;
    std::string log;
};
inline Candump candump(const std::string& dir, const std::string& interface) {
    // candump -L writes the log to stdout; a filter with an error mask adds error frames.
    const std::string log = dir + "/candump-" + interface + ".log";
    return {std::make_unique<Process>(std::vector<std::string>{"candump", "-L", "-r", "16000000",
                                                               interface + ",0:0,#FFFFFFFF"},
                                      log, dir + "/candump-" + interface + ".err"),
            log};
}

// candump may still be reading its queue (it writes through stdio, slower than fovea):
// stop it once its log has not grown for a second, so it has read everything.
inline void stop_candump(Candump& c) {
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

inline std::uint64_t sum_of(const std::vector<std::string>& comments, const std::string& what) {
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
inline long long summary_number(const std::string& err, const std::string& bus,
                                const std::string& label) {
    const std::regex pattern("bus '" + bus + "': .*" + label + " ([0-9]+)");
    std::smatch m;
    return std::regex_search(err, m, pattern) ? std::stoll(m[1]) : -1;
}

// Fovea's frames must be candump's, in the same order, except exactly `dropped` of them.
inline void expect_same_frames(const Log& fovea, const Log& reference, std::uint64_t dropped) {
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

// One CSV line split into fields (RFC 4180 quotes, as fovea writes them).
inline std::vector<std::string> csv_fields(const std::string& line) {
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
inline DecodedValues fovea_decode(const std::string& dir, std::vector<std::string> args,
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
inline void expect_live_equals_decoded(const std::vector<CsvSample>& samples,
                                       const std::string& bus, const DecodedValues& decoded,
                                       std::size_t decoded_rows) {
    std::map<std::string, std::vector<double>> live;
    std::size_t live_rows = 0;
    for (const auto& s : samples) {
        if (s.signal == bus + ".bus_state" || s.signal == bus + ".tx_errors" ||
            s.signal == bus + ".rx_errors" || s.signal == bus + ".frames_dropped" ||
            s.signal == bus + ".recording")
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
inline void compress_log_time(const std::string& from, const std::string& to, long long factor) {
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
inline void expect_same_payloads(const Log& got, const Log& played) {
    ASSERT_EQ(got.frames.size(), played.frames.size());
    for (std::size_t i = 0; i < got.frames.size(); ++i) {
        CanFrame a = got.frames[i], b = played.frames[i];
        a.t_ns = b.t_ns = 0;
        a.bus = b.bus = 0;
        ASSERT_TRUE(same_frame(a, b))
            << "frame " << i << ": " << describe(a) << " vs " << describe(b);
    }
}

// The quality sequence of one signal in the samples CSV: "good", "bad/no_communication" ...
inline std::vector<std::string> qualities(const std::vector<CsvSample>& samples) {
    std::vector<std::string> q;
    for (const auto& s : samples)
        if (q.empty() || q.back() != s.quality) q.push_back(s.quality);
    return q;
}

inline CanFrame error_frame(std::uint32_t classes, std::uint8_t crtl, std::uint8_t tx,
                            std::uint8_t rx) {
    CanFrame f;
    f.flags = CanFrame::kError;
    f.id = classes;
    f.len = CAN_ERR_DLC;
    f.data[1] = crtl;
    f.data[6] = tx;
    f.data[7] = rx;
    return f;
}

}  // namespace fovea::vmtest
