#include "adapters/can/socketcan_source.h"

#include <gtest/gtest.h>
#include <linux/can.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <thread>

#include "adapters/can/detail/can_socket.h"

namespace fovea::adapters::can {
namespace {

using models::Sample;

TEST(SocketCanFrame, ClassicFrameWithExtendedId) {
    can_frame raw{};
    raw.can_id = 0x18FEF100u | CAN_EFF_FLAG;
    raw.len = 3;
    raw.data[0] = 0xDE, raw.data[1] = 0xAD, raw.data[2] = 0xBE,
    raw.data[3] = 0xEF;  // [3] beyond len
    CanFrame f;
    f.data.fill(0x55);
    ASSERT_TRUE(detail::to_can_frame(&raw, CAN_MTU, f));
    EXPECT_EQ(f.id, 0x18FEF100u);
    EXPECT_EQ(f.flags, CanFrame::kExtended);
    EXPECT_EQ(f.len, 3);
    EXPECT_EQ(f.data[2], 0xBE);
    EXPECT_EQ(f.data[3], 0) << "bytes beyond the length are cleared";
}

TEST(SocketCanFrame, RemoteAndErrorFrames) {
    can_frame raw{};
    raw.can_id = 0x123 | CAN_RTR_FLAG;
    raw.len = 4;
    CanFrame f;
    ASSERT_TRUE(detail::to_can_frame(&raw, CAN_MTU, f));
    EXPECT_EQ(f.id, 0x123u);
    EXPECT_TRUE(f.remote());
    EXPECT_EQ(f.len, 4);
    raw.can_id = CAN_ERR_FLAG | 0x44;
    raw.len = 8;
    ASSERT_TRUE(detail::to_can_frame(&raw, CAN_MTU, f));
    EXPECT_TRUE(f.error());
    EXPECT_FALSE(f.extended());
    EXPECT_EQ(f.id, 0x44u) << "the class bits, without CAN_ERR_FLAG";
}

TEST(SocketCanFrame, FdFrameKeepsBrsEsiAnd64Bytes) {
    canfd_frame raw{};
    raw.can_id = 0x7E0;
    raw.len = 64;
    raw.flags = CANFD_BRS | CANFD_ESI;
    for (int i = 0; i < 64; ++i) raw.data[i] = static_cast<std::uint8_t>(i);
    CanFrame f;
    ASSERT_TRUE(detail::to_can_frame(&raw, CANFD_MTU, f));
    EXPECT_EQ(f.flags, CanFrame::kFd | CanFrame::kBrs | CanFrame::kEsi);
    EXPECT_EQ(f.len, 64);
    EXPECT_EQ(f.data[63], 63);
}

TEST(SocketCanFrame, RefusesUnknownSizesAndClampsLengths) {
    canfd_frame raw{};
    CanFrame f;
    EXPECT_FALSE(detail::to_can_frame(&raw, 8, f));
    EXPECT_FALSE(detail::to_can_frame(&raw, CANFD_MTU + 1, f));
    raw.len = 15;  // a classic DLC above 8 (len8_dlc territory) still carries 8 bytes
    ASSERT_TRUE(detail::to_can_frame(&raw, CAN_MTU, f));
    EXPECT_EQ(f.len, 8);
}

// Collects what a source offers, from its thread.
class CollectingSink final : public models::SampleSink {
  public:
    std::size_t offer(std::span<const Sample> batch) override {
        std::lock_guard lock(mutex_);
        samples_.insert(samples_.end(), batch.begin(), batch.end());
        return batch.size();
    }
    bool push(std::span<const Sample> batch) override {
        offer(batch);
        return true;
    }
    std::vector<Sample> samples() const {
        std::lock_guard lock(mutex_);
        return samples_;
    }

  private:
    mutable std::mutex mutex_;
    std::vector<Sample> samples_;
};

TEST(SocketCanSource, RefusesToSendUnlessTransmitIsEnabled) {
    SocketCanSource listen_only({.name = "b", .interface = "vcan0"});
    CanFrame f;
    f.id = 0x123;
    EXPECT_EQ(listen_only.send(f), std::make_error_code(std::errc::operation_not_permitted));
    SocketCanConfig config{.name = "b", .interface = "vcan0"};
    config.transmit = true;
    SocketCanSource may_send(config);
    EXPECT_EQ(may_send.send(f), std::make_error_code(std::errc::not_connected)) << "not started";
}

// The build machines have no CAN in their kernel, and no interface of this name exists
// anywhere: either way the source cannot open the bus. It must say so, mark every
// signal Bad exactly once however often it retries, and stop cleanly.
TEST(SocketCanSource, MissingBusTurnsEverySignalBadOnceAndKeepsRetrying) {
    SocketCanConfig config{.name = "body", .interface = "fovea-none0"};
    config.retry_initial = std::chrono::milliseconds(1);
    config.retry_max = std::chrono::milliseconds(4);
    config.signals = {7, 8, 9};
    config.health = {.bus_state = 10, .tx_errors = 11, .rx_errors = 12, .frames_dropped = 13};
    SocketCanSource source(config);
    CollectingSink sink;
    source.start(sink);
    for (int i = 0; i < 2000 && source.status().errors == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // room for several retries
    const SourceStatus running = source.status();
    source.stop();

    EXPECT_EQ(running.state, LinkState::Down);
    EXPECT_EQ(running.errors, 1u) << "a retry that fails again is not a new error";
    EXPECT_FALSE(running.last_error.empty());
    EXPECT_TRUE(running.last_error.find("socket(PF_CAN") != std::string::npos ||
                running.last_error.find("fovea-none0") != std::string::npos)
        << running.last_error;
    std::map<models::SignalId, int> bad;
    for (const Sample& s : sink.samples()) {
        EXPECT_TRUE(s.quality.is_bad());
        EXPECT_EQ(s.quality.reason, models::QualityReason::NoCommunication);
        EXPECT_TRUE(std::isnan(s.value));
        ++bad[s.signal];
    }
    EXPECT_EQ(bad.size(), 7u);
    for (const auto& [id, n] : bad) EXPECT_EQ(n, 1) << "signal " << id;
    EXPECT_EQ(source.status().state, LinkState::Stopped);
    EXPECT_EQ(source.stats().link_losses, 0u) << "it never was up";
}

}  // namespace
}  // namespace fovea::adapters::can
