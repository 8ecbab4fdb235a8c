#pragma once
// Helpers for the vcan tests that run inside the throwaway VM (run_vm_tests.sh): child
// processes (fovea, can-utils), waiting for sockets to bind, raw frames, and reading
// what fovea wrote (samples CSV, candump recordings).

#include <string>
#include <vector>

#include "adapters/can/frame.h"
#include "adapters/can/log_reader.h"

namespace fovea::vmtest {

// A child process with stdout and stderr sent to files.
class Process {
  public:
    Process(std::vector<std::string> argv, const std::string& out_file,
            const std::string& err_file);
    ~Process();  // kills it if still running
    Process(const Process&) = delete;
    Process& operator=(const Process&) = delete;

    int pid() const { return pid_; }
    bool running();
    void signal(int sig);
    // Waits for the exit; returns the exit code, or 128 + signal. -1 after `timeout_s`.
    int wait(double timeout_s = 60);
    const std::string& name() const { return argv0_; }

  private:
    int pid_ = -1;
    int status_ = -1;
    std::string argv0_;
};

// Runs a command line through /bin/sh and returns its exit code.
int sh(const std::string& command);
std::string read_text(const std::string& path);
void write_text(const std::string& path, const std::string& text);
void sleep_s(double seconds);

// CAN_RAW sockets the kernel has bound to `interface` with an error filter
// (/proc/net/can/rcvlist_err): each of fovea's buses, and candump with "#FFFFFFFF".
int error_receivers(const std::string& interface);
// Waits until error_receivers(interface) reaches `n` (false after `timeout_s`).
bool wait_for_error_receivers(const std::string& interface, int n, double timeout_s = 30);
// Frames the kernel's CAN core has sent, all interfaces (/proc/net/can/stats "TXF").
long long can_frames_transmitted();

// Sends frames as a peer would (a CAN_RAW socket of this process); for error frames
// `f.id` holds the CAN_ERR_* class bits and CAN_ERR_FLAG is set on the way out.
void send_frames(const std::string& interface, const std::vector<adapters::can::CanFrame>& frames);

struct CsvSample {
    double t = 0;
    std::string signal;
    double value = 0;
    std::string quality;
};
// fovea run --samples output: time,signal,value,unit,quality.
std::vector<CsvSample> read_samples_csv(const std::string& path);
std::vector<CsvSample> samples_of(const std::vector<CsvSample>& all, const std::string& signal);

struct Log {
    std::vector<adapters::can::CanFrame> frames;
    adapters::can::LogStats stats;
    std::vector<std::string> comments;  // lines starting with '#', without the '#'
};
// Every file (concatenated, in the given order) read with Fovea's candump reader.
Log read_candump(const std::vector<std::string>& files);
// The recording's files in `dir`, oldest first.
std::vector<std::string> recording_files(const std::string& dir);
// Frames found in the recording files of `dir` so far (whole lines only).
std::size_t recorded_frames(const std::string& dir);

// "t=..., id=123, flags=..., len=8, data=..." for messages.
std::string describe(const adapters::can::CanFrame& f);
// Same capture time (to the microsecond a log keeps), id, flags, length and payload.
bool same_frame(const adapters::can::CanFrame& a, const adapters::can::CanFrame& b);

}  // namespace fovea::vmtest
