// The vcan tests (issue 3, item 7), run inside the throwaway VM by run_vm_tests.sh with
// vcan0 and vcan1 up (MTU 72): fovea itself against can-utils peers nobody here wrote.
// Every test starts fovea, drives the bus, stops it (SIGINT as a user would, or SIGKILL)
// and checks what it recorded (candump logs), sampled (--samples CSV) and reported.
// This file: frames in, recordings out (a, c, f, and item 5's kill -9).

#include <gtest/gtest.h>
#include <linux/can/error.h>
#include <signal.h>
#include <time.h>

#include "tests/can/vm/fovea_run.h"

namespace fovea::vmtest {
namespace {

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
// candump records them: "##<flags>" with the flags byte as the kernel gave it (BRS, and
// FDF on kernels that mark FD frames: "##5"), then 128 hex digits.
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
    // Byte for byte: the flags digit of every line is candump's.
    const auto flag_digits = [](const std::string& text) {
        std::string digits;
        for (auto at = text.find("##"); at != std::string::npos; at = text.find("##", at + 2))
            if (at + 2 < text.size()) digits += text[at + 2];
        return digits;
    };
    std::string recorded;
    for (const auto& file : fovea.recording("fd")) recorded += read_text(file);
    const std::string reference_digits = flag_digits(read_text(fovea.dir() + "/candump-vcan0.log"));
    ASSERT_FALSE(reference_digits.empty());
    EXPECT_EQ(flag_digits(recorded), reference_digits);
    std::fprintf(stderr, "vm: fd: candump and fovea both write \"##%c\"\n", reference_digits[0]);
}

// Item 5: fovea killed with SIGKILL while recording a busy bus. Its recording reads
// cleanly (at most the very last line torn), holds candump's frames in order from the
// first, and has every frame that arrived more than the flush period (1 s) before the
// kill.
TEST(Vcan, RecordingSurvivesKill9WithAtMostOneSecondLost) {
    FoveaRun fovea("kill9", bus_toml("k", "vcan0", false), {"vcan0"});
    ASSERT_TRUE(fovea.wait_ready());
    auto reference = candump(fovea.dir(), "vcan0");
    ASSERT_TRUE(wait_for_error_receivers("vcan0", 2));
    auto gen =
        peer(fovea.dir(), "cangen", {"cangen", "vcan0", "-g", "1", "-p", "10", "-n", "20000"});
    sleep_s(4.0);
    timespec now;
    ::clock_gettime(CLOCK_REALTIME, &now);
    const std::int64_t killed_at = std::int64_t{now.tv_sec} * 1'000'000'000 + now.tv_nsec;
    fovea.kill();
    gen->signal(SIGINT);
    gen->wait(30);
    stop_candump(reference);

    const auto files = fovea.recording("k");
    ASSERT_EQ(files.size(), 1u);
    const std::string text = read_text(files[0]);
    EXPECT_EQ(text.find("end of file"), std::string::npos)
        << "a killed fovea writes no closing line";
    const Log rec = read_candump(files);
    const bool torn = !text.empty() && text.back() != '\n';
    EXPECT_LE(rec.stats.malformed, torn ? 1u : 0u);
    const Log ref = read_candump({reference.log});
    std::size_t due = 0;  // frames the flush policy promises to have written
    for (const auto& f : ref.frames) due += f.t_ns < killed_at - 1'000'000'000;
    ASSERT_GT(due, 200u) << "the bus was not busy before the kill";
    EXPECT_GE(rec.frames.size(), due);
    const std::size_t whole = rec.frames.size() - (torn ? 1 : 0);  // a torn line may parse shorter
    ASSERT_LE(whole, ref.frames.size());
    for (std::size_t i = 0; i < whole; ++i)
        ASSERT_TRUE(same_frame(rec.frames[i], ref.frames[i]))
            << "frame " << i << ": " << describe(rec.frames[i]);
    std::fprintf(
        stderr,
        "vm: kill -9: %zu frames recorded, %zu were more than 1 s old at the kill; the newest "
        "recorded is %.3f s older than the kill\n",
        rec.frames.size(), due,
        rec.frames.empty() ? 0.0 : static_cast<double>(killed_at - rec.frames.back().t_ns) * 1e-9);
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
