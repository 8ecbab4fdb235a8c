#pragma once
// Text forms of frames shared by `fovea decode` and the tests: the raw-frame CSV row
// `time,bus,id,ext,fd,brs,esi,rtr,err,dlc,data` and the time column.

#include <cstdint>
#include <string>
#include <string_view>

#include "adapters/can/frame.h"

namespace fovea::adapters::can {

inline constexpr std::string_view kFrameCsvHeader = "time,bus,id,ext,fd,brs,esi,rtr,err,dlc,data";

// Seconds with 6 decimals when the time is a whole microsecond (every log format),
// else 9: deterministic and exact.
void append_time(std::string& out, std::int64_t t_ns);
// The identifier as candump writes it: 3 hex digits (standard) or 8 (extended, error).
void append_id(std::string& out, const CanFrame& f);
// One CSV row with its '\n'; `dlc` is the payload length (the requested length for
// remote frames), `data` contiguous upper-case hex.
void append_frame_csv(std::string& out, const CanFrame& f, std::string_view bus);

}  // namespace fovea::adapters::can
