// The vcan tests (issue 3, item 7), run inside the throwaway VM by run_vm_tests.sh with
// vcan0 and vcan1 up (MTU 72): fovea itself against can-utils peers nobody here wrote.
// Every test starts fovea, drives the bus, stops it (SIGINT as a user would, or SIGKILL)
// and checks what it recorded (candump logs), sampled (--samples CSV) and reported.
// This file: the bus itself: link loss (d) and error frames (e).

#include <gtest/gtest.h>
#include <linux/can/error.h>
#include <signal.h>
#include <time.h>

#include "tests/can/vm/fovea_run.h"

namespace fovea::vmtest {
namespace {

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

}  // namespace
}  // namespace fovea::vmtest
