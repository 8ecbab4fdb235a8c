// The vcan tests (issue 3, item 7), run inside the throwaway VM by run_vm_tests.sh with
// vcan0 and vcan1 up (MTU 72): fovea itself against can-utils peers nobody here wrote.
// Every test starts fovea, drives the bus, stops it (SIGINT as a user would, or SIGKILL)
// and checks what it recorded (candump logs), sampled (--samples CSV) and reported.
// This file: live decoding equals `fovea decode` of the same log (b, c) and the example project
// (item 6).

#include <gtest/gtest.h>
#include <linux/can/error.h>
#include <signal.h>
#include <time.h>

#include "tests/can/vm/fovea_run.h"

namespace fovea::vmtest {
namespace {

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

// Issue #21 item 7: the alarms of a log played onto vcan0 by canplayer (the kernel
// stamps every frame anew) match the journal of a replay of the same log, within
// --tolerance. The demo vehicle's first 120 s, 8 times faster, bring the rear tyre's
// low-pressure and the coolant alarms, about 2.8 s apart. The tolerance is 400 ms: in an
// emulated VM on a loaded host canplayer falls behind its log at 12 k frames/s (seen: one
// event more than 150 ms late), and 400 ms still tells a missing or reordered event.
TEST(Vcan, AlarmsOfALogPlayedOntoTheBusMatchItsReplayWithinTheTolerance) {
    const std::string dir = "/tmp/tolerance-reference";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string demo = dir + "/demo.log", played = dir + "/played.log";
    const std::string project = "/fovea/data/docs/examples/vcan.toml";
    ASSERT_EQ(sh(fovea_bin() + " sim --for 120s --interface vcan0 --out " + demo), 0);
    compress_log_time(demo, played, 8);
    const std::string expected = dir + "/expected.csv";
    ASSERT_EQ(sh(fovea_bin() + " replay " + project + " --headless --speed max --log " + played +
                 " --alarms " + expected + " 2>" + dir + "/replay.err"),
              0)
        << read_text(dir + "/replay.err");
    const std::string reference = read_text(expected);
    ASSERT_NE(reference.find("TyrePressureLowRL"), std::string::npos) << reference;

    FoveaRun fovea("tolerance", "@" + project, {"vcan0"},
                   {"--expect-alarms", expected, "--tolerance", "400ms"});
    ASSERT_TRUE(fovea.wait_ready());
    auto player = peer(fovea.dir(), "canplayer", {"canplayer", "-I", played});
    ASSERT_EQ(player->wait(120), 0) << read_text(fovea.dir() + "/canplayer.err");
    EXPECT_EQ(fovea.stop(), 0) << fovea.err();
    EXPECT_NE(fovea.err().find("the alarms match " + expected), std::string::npos) << fovea.err();
}

}  // namespace
}  // namespace fovea::vmtest
