#include "adapters/can/bus_state.h"

#include <linux/can/error.h>

namespace fovea::adapters::can {

std::string_view to_string(BusState s) {
    switch (s) {
        case BusState::ErrorActive:
            return "error-active";
        case BusState::ErrorWarning:
            return "error-warning";
        case BusState::ErrorPassive:
            return "error-passive";
        case BusState::BusOff:
            return "bus-off";
    }
    return "invalid";
}

ErrorFrameInfo decode_error_frame(const CanFrame& frame) {
    ErrorFrameInfo info;
    if (!frame.error()) return info;
    const std::uint32_t classes = frame.id;
    // Error frames carry CAN_ERR_DLC (8) bytes; a shorter one (a hand-made frame) reads
    // its missing bytes as zero, which the kernel defines as "unspecified".
    auto byte = [&](int i) -> std::uint8_t { return i < frame.len ? frame.data[i] : 0; };

    if (classes & CAN_ERR_CRTL) {
        const std::uint8_t status = byte(1);
        if (status & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE))
            info.state = BusState::ErrorPassive;
        else if (status & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING))
            info.state = BusState::ErrorWarning;
        else if (status & CAN_ERR_CRTL_ACTIVE)
            info.state = BusState::ErrorActive;
        info.controller_overflow = status & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW);
    }
    if (classes & CAN_ERR_RESTARTED) {
        info.restarted = true;
        info.state = BusState::ErrorActive;
    }
    // Bus-off wins over anything else the same frame says.
    if (classes & CAN_ERR_BUSOFF) info.state = BusState::BusOff;
    // data[6], data[7] are the counters only when CAN_ERR_CNT says so (linux/can/error.h);
    // without the flag they are unspecified and may be zero.
    if (classes & CAN_ERR_CNT) {
        info.tx_errors = byte(6);
        info.rx_errors = byte(7);
    }
    return info;
}

std::optional<BusHealth> BusStateTracker::on_error_frame(const CanFrame& frame) {
    if (!frame.error()) return std::nullopt;
    ++error_frames_;
    const ErrorFrameInfo info = decode_error_frame(frame);
    if (info.controller_overflow) ++controller_overflows_;
    BusHealth next = health_;
    if (info.state) next.state = *info.state;
    if (info.tx_errors) {
        next.counters_known = true;
        next.tx_errors = *info.tx_errors;
        next.rx_errors = info.rx_errors.value_or(0);
    } else if (info.restarted) {
        // Bus-off recovery clears both counters (ISO 11898-1 12.1.4.2).
        next.tx_errors = next.rx_errors = 0;
    }
    if (next == health_) return std::nullopt;
    health_ = next;
    return health_;
}

}  // namespace fovea::adapters::can
