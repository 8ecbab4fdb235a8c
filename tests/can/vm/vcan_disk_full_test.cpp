// Issue #24, disk full while recording, inside the VM: the record dir of a recording
// `fovea run` on vcan0 is a 64 KiB tmpfs, and cangen sends until it is full. Recording
// stops with the reason (stderr, the bus's last error) and the `<bus>.recording` signal
// turns 0, which the project's alarm raises; monitoring goes on (decoded samples keep
// arriving after the disk filled), and the one file written reads back whole.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/can/vm/fovea_run.h"

namespace fovea::vmtest {
namespace {

// The time of the first sample of `signal` with `value`; -1 when there is none.
double first_time_of(const std::vector<CsvSample>& samples, const std::string& signal,
                     double value) {
    for (const auto& s : samples)
        if (s.signal == signal && s.value == value) return s.t;
    return -1;
}

TEST(VcanDiskFull, RecordingStopsWithAnAlarmMonitoringGoesOnAndTheFileReadsWhole) {
    const std::string dir = "/tmp/disk_full";
    const std::string full = dir + "/full";  // the small filesystem
    sh("umount " + full + " 2>/dev/null");
    fs::remove_all(dir);
    fs::create_directories(full);
    ASSERT_EQ(sh("mount -t tmpfs -o size=64k full " + full), 0);
    const std::string project = dir + "/project.toml";
    write_text(project, "[project]\nname = \"Disk full\"\n\n" +
                            bus_toml("body", "vcan0", false,
                                     "dbc = [\"/fovea/data/models/demo/demo.dbc\"]\n") +
                            "[record]\ndir = \"" + full +
                            "/rec\"\nflush = \"200ms\"\n\n"
                            "[[alarm]]\nname = \"RecordingStopped\"\nkind = \"state\"\n"
                            "signal = \"body.recording\"\nlimit = 0\npriority = \"high\"\n"
                            "message = \"recording of bus body stopped\"\n");
    const int baseline = error_receivers("vcan0");
    Process fovea({fovea_bin(), "run", "--headless", project, "--for", "25s", "--samples",
                   dir + "/samples.csv", "--alarms", dir + "/alarms.csv"},
                  dir + "/fovea.out", dir + "/fovea.err");
    ASSERT_TRUE(wait_for_error_receivers("vcan0", baseline + 1)) << read_text(dir + "/fovea.err");
    // EngineSpeed (0x100) as fast as the VM sends (a few hundred frames/s under TCG): 64 KiB
    // of candump lines (about 1,800) in a few seconds.
    auto gen =
        peer(dir, "cangen",
             {"cangen", "vcan0", "-g", "0.2", "-I", "100", "-L", "2", "-D", "r", "-p", "10"});
    const int rc = fovea.wait(120);
    gen->signal(SIGINT);
    gen->wait(10);
    const std::string err = read_text(dir + "/fovea.err");
    std::fprintf(stderr, "vm: fovea exited with %d; stderr:\n%s", rc, err.c_str());
    EXPECT_EQ(rc, 0);
    EXPECT_NE(err.find("No space left on device; recording stopped"), std::string::npos);

    const bool said_why =
        err.find("No space left on device; recording stopped") != std::string::npos;
    soak_row("disk_full_error_reported", said_why ? "1" : "0", "1", "runs", said_why);
    const auto samples = read_samples_csv(dir + "/samples.csv");
    const double started = first_time_of(samples, "body.recording", 1);
    const double stopped = first_time_of(samples, "body.recording", 0);
    ASSERT_GT(started, 0) << "the recording signal is 1 from the start";
    ASSERT_GT(stopped, started) << "the disk never filled: no sample body.recording = 0";
    // Monitoring goes on: decoded samples for at least 3 s after the disk filled.
    double last_decoded = 0;
    std::size_t after = 0;
    for (const auto& s : samples)
        if (s.signal == "engine_speed" || s.signal == "EngineSpeed.engine_speed") {
            last_decoded = std::max(last_decoded, s.t);
            if (s.t > stopped) ++after;
        }
    EXPECT_GT(last_decoded, stopped + 3) << "samples stopped with the recording";
    std::fprintf(stderr, "vm: the disk filled %.1f s into the run; %zu samples after\n",
                 stopped - started, after);
    soak_row("disk_full_monitoring_after", std::to_string(last_decoded - stopped), ">3", "s",
             last_decoded > stopped + 3);

    // The alarm: its rule went to unack at the moment the signal turned 0.
    const std::string journal = read_text(dir + "/alarms.csv");
    const bool alarmed =
        journal.find("body.recording,RecordingStopped,normal,unack") != std::string::npos;
    EXPECT_TRUE(alarmed) << journal;
    soak_row("disk_full_alarm_raised", alarmed ? "1" : "0", "1", "runs", alarmed);

    // One file (no torn file per retry), every line whole: no malformed record, and the
    // frames fovea says it recorded.
    const auto files = recording_files(full + "/rec");
    ASSERT_FALSE(files.empty());
    EXPECT_EQ(files.size(), 1u);
    const Log log = read_candump(files);
    EXPECT_EQ(log.stats.malformed, 0u);
    soak_row("disk_full_files", std::to_string(files.size()), "1", "files", files.size() == 1);
    soak_row("disk_full_malformed_lines", std::to_string(log.stats.malformed), "0", "lines",
             log.stats.malformed == 0);
    soak_row("disk_full_frames_read_back", std::to_string(log.frames.size()), "-", "frames", true);
    EXPECT_GT(log.frames.size(), 500u);
    EXPECT_EQ(static_cast<long long>(log.frames.size()), summary_number(err, "body", "recorded"));
    std::size_t decoded_rows = 0;
    fovea_decode(dir, {"--dbc", "/fovea/data/models/demo/demo.dbc", files[0]}, &decoded_rows);
    EXPECT_EQ(decoded_rows, log.frames.size());
    EXPECT_EQ(read_text(dir + "/decode.err").find("malformed"), std::string::npos)
        << read_text(dir + "/decode.err");
    sh("umount " + full);
}

}  // namespace
}  // namespace fovea::vmtest
