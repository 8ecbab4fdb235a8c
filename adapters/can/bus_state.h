#pragma once
// The fault confinement state of a CAN controller (ISO 11898-1 section 12.1.4: error
// active, warning at 96, error passive at 128, bus off at 256) as SocketCAN reports it in
// error frames (linux/can/error.h), and the tracker that turns a stream of error frames
// into state changes.
// Thread contract: plain values; a BusStateTracker belongs to one thread (the bus's).

#include <cstdint>
#include <optional>
#include <string_view>

#include "adapters/can/frame.h"

namespace fovea::adapters::can {

// Ordered by severity, so max() picks the worse.
enum class BusState : std::uint8_t {
    ErrorActive = 0,
    ErrorWarning = 1,
    ErrorPassive = 2,
    BusOff = 3
};
// "error-active", "error-warning", "error-passive", "bus-off": the text recordings use.
std::string_view to_string(BusState s);

struct BusHealth {
    BusState state = BusState::ErrorActive;
    bool counters_known = false;  // the controller has sent its error counters
    std::uint8_t tx_errors = 0;   // transmit error counter (TEC)
    std::uint8_t rx_errors = 0;   // receive error counter (REC)
    friend bool operator==(const BusHealth&, const BusHealth&) = default;
};

// What one error frame says. `id` of an error frame holds CAN_ERR_* class bits.
struct ErrorFrameInfo {
    std::optional<BusState> state;     // set when the frame states or implies a state
    bool restarted = false;            // CAN_ERR_RESTARTED: the controller left bus-off
    bool controller_overflow = false;  // CAN_ERR_CRTL_RX/TX_OVERFLOW: frames lost in the controller
    std::optional<std::uint8_t> tx_errors, rx_errors;
};

// Decodes one error frame. Not an error frame: nothing set.
ErrorFrameInfo decode_error_frame(const CanFrame& frame);

class BusStateTracker {
  public:
    // Folds in one error frame; returns the new health when it changed.
    std::optional<BusHealth> on_error_frame(const CanFrame& frame);
    // The interface came (back) up: a controller starts error-active with zero counters.
    void reset() { health_ = {}; }

    const BusHealth& health() const { return health_; }
    std::uint64_t error_frames() const { return error_frames_; }
    std::uint64_t controller_overflows() const { return controller_overflows_; }

  private:
    BusHealth health_;
    std::uint64_t error_frames_ = 0;
    std::uint64_t controller_overflows_ = 0;
};

}  // namespace fovea::adapters::can
