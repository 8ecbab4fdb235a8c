#include "adapters/can/bus_state.h"

#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <chrono>

#include "adapters/can/backoff.h"
#include "adapters/can/drop_counter.h"

namespace fovea::adapters::can {
namespace {

// An error frame as the kernel builds it (drivers/net/can/dev: can_change_state(),
// can_bus_off()): class bits in the id, details in data[1], counters in data[6..7].
CanFrame error_frame(std::uint32_t classes, std::uint8_t crtl = 0, std::uint8_t tx = 0,
                     std::uint8_t rx = 0) {
    CanFrame f;
    f.flags = CanFrame::kError;
    f.id = classes;
    f.len = CAN_ERR_DLC;
    f.data[1] = crtl;
    f.data[6] = tx;
    f.data[7] = rx;
    return f;
}

TEST(BusState, ControllerWarningPassiveAndActiveFromCrtlByte) {
    EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING)).state,
              BusState::ErrorWarning);
    EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING)).state,
              BusState::ErrorWarning);
    EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE)).state,
              BusState::ErrorPassive);
    // Both directions at once: the worse one counts.
    EXPECT_EQ(decode_error_frame(
                  error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE | CAN_ERR_CRTL_RX_WARNING))
                  .state,
              BusState::ErrorPassive);
    EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE)).state,
              BusState::ErrorActive);
}

TEST(BusState, BusOffWinsAndRestartReturnsToErrorActive) {
    const auto off =
        decode_error_frame(error_frame(CAN_ERR_BUSOFF | CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE));
    EXPECT_EQ(off.state, BusState::BusOff);
    const auto restarted = decode_error_frame(error_frame(CAN_ERR_RESTARTED));
    EXPECT_TRUE(restarted.restarted);
    EXPECT_EQ(restarted.state, BusState::ErrorActive);
}

TEST(BusState, CountersOnlyWhenCntFlagSaysSo) {
    const auto with = decode_error_frame(
        error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_TX_PASSIVE, 130, 7));
    ASSERT_TRUE(with.tx_errors && with.rx_errors);
    EXPECT_EQ(*with.tx_errors, 130);
    EXPECT_EQ(*with.rx_errors, 7);
    const auto without =
        decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE, 130, 7));
    EXPECT_FALSE(without.tx_errors);
}

TEST(BusState, ProtocolAndAckErrorsChangeNoState) {
    const auto prot =
        decode_error_frame(error_frame(CAN_ERR_PROT | CAN_ERR_ACK | CAN_ERR_BUSERROR));
    EXPECT_FALSE(prot.state);
    CanFrame data_frame;
    data_frame.id = CAN_ERR_BUSOFF;  // an ordinary frame with that id is not an error frame
    EXPECT_FALSE(decode_error_frame(data_frame).state);
}

TEST(BusState, ShortErrorFrameReadsMissingBytesAsUnspecified) {
    CanFrame f = error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_RX_PASSIVE, 99, 99);
    f.len = 2;  // data[6..7] are beyond the frame
    const auto info = decode_error_frame(f);
    EXPECT_EQ(info.state, BusState::ErrorPassive);
    EXPECT_EQ(info.tx_errors, 0);
    EXPECT_EQ(info.rx_errors, 0);
}

TEST(BusStateTracker, ReportsOnlyChangesAndCountsEveryErrorFrame) {
    BusStateTracker t;
    EXPECT_EQ(t.health().state, BusState::ErrorActive);
    auto c =
        t.on_error_frame(error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_TX_WARNING, 96, 0));
    ASSERT_TRUE(c);
    EXPECT_EQ(c->state, BusState::ErrorWarning);
    EXPECT_TRUE(c->counters_known);
    EXPECT_EQ(c->tx_errors, 96);
    // The same state and counters again: no change to report.
    EXPECT_FALSE(
        t.on_error_frame(error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_TX_WARNING, 96, 0)));
    // A protocol error keeps the state; new counters are a change.
    c = t.on_error_frame(error_frame(CAN_ERR_PROT | CAN_ERR_CNT, 0, 100, 2));
    ASSERT_TRUE(c);
    EXPECT_EQ(c->state, BusState::ErrorWarning);
    EXPECT_EQ(c->tx_errors, 100);
    EXPECT_EQ(c->rx_errors, 2);
    c = t.on_error_frame(error_frame(CAN_ERR_BUSOFF));
    ASSERT_TRUE(c);
    EXPECT_EQ(c->state, BusState::BusOff);
    EXPECT_EQ(c->tx_errors, 100);  // counters stay as last reported
    c = t.on_error_frame(error_frame(CAN_ERR_RESTARTED));
    ASSERT_TRUE(c);
    EXPECT_EQ(c->state, BusState::ErrorActive);
    EXPECT_EQ(c->tx_errors, 0);  // bus-off recovery clears the counters
    EXPECT_EQ(t.error_frames(), 5u);
    CanFrame data;
    data.id = 0x123;
    EXPECT_FALSE(t.on_error_frame(data));
    EXPECT_EQ(t.error_frames(), 5u);
}

TEST(BusStateTracker, CountsControllerOverflows) {
    BusStateTracker t;
    t.on_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW));
    t.on_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_OVERFLOW | CAN_ERR_CRTL_RX_WARNING));
    EXPECT_EQ(t.controller_overflows(), 2u);
    EXPECT_EQ(t.health().state, BusState::ErrorWarning);
}

TEST(BusState, NamesAsRecordingsWriteThem) {
    EXPECT_EQ(to_string(BusState::ErrorActive), "error-active");
    EXPECT_EQ(to_string(BusState::ErrorWarning), "error-warning");
    EXPECT_EQ(to_string(BusState::ErrorPassive), "error-passive");
    EXPECT_EQ(to_string(BusState::BusOff), "bus-off");
}

TEST(DropCounter, AddsDeltasOfTheKernelCounter) {
    DropCounter d;
    EXPECT_EQ(d.update(0), 0u);
    EXPECT_EQ(d.update(5), 5u);
    EXPECT_EQ(d.update(5), 0u);
    EXPECT_EQ(d.update(12), 7u);
    EXPECT_EQ(d.total(), 12u);
}

TEST(DropCounter, SurvivesThe32BitCounterWrapping) {
    DropCounter d;
    d.update(0xFFFFFFF0u);
    EXPECT_EQ(d.total(), 0xFFFFFFF0u);
    EXPECT_EQ(d.update(0xFFFFFFFFu), 15u);
    EXPECT_EQ(d.update(3u), 4u);  // 0xFFFFFFFF -> 0 -> 1 -> 2 -> 3
    EXPECT_EQ(d.total(), 0xFFFFFFFFull + 4u);
}

TEST(DropCounter, NewSocketCountsFromZeroWithoutLosingTheTotal) {
    DropCounter d;
    d.update(40);
    d.new_socket();
    EXPECT_EQ(d.update(2), 2u);
    EXPECT_EQ(d.total(), 42u);
}

TEST(Backoff, DoublesUpToTheMaximumAndResets) {
    using namespace std::chrono;
    Backoff b(milliseconds(50), milliseconds(300));
    EXPECT_EQ(b.next(), milliseconds(50));
    EXPECT_EQ(b.next(), milliseconds(100));
    EXPECT_EQ(b.next(), milliseconds(200));
    EXPECT_EQ(b.next(), milliseconds(300));
    EXPECT_EQ(b.next(), milliseconds(300));
    EXPECT_EQ(b.attempts(), 5u);
    b.reset();
    EXPECT_EQ(b.attempts(), 0u);
    EXPECT_EQ(b.next(), milliseconds(50));
}

TEST(Backoff, MaximumBelowInitialIsTheInitial) {
    using namespace std::chrono;
    Backoff b(milliseconds(50), milliseconds(10));
    EXPECT_EQ(b.next(), milliseconds(50));
    EXPECT_EQ(b.next(), milliseconds(50));
}

}  // namespace
}  // namespace fovea::adapters::can
