#pragma once
// Names and registers the signals a bus's DBC databases define, the same way for a live
// bus (SocketCAN), a replayed log and the simulator, so a project names a signal once.
//
// Naming rule: the DBC signal's own name when no other message on the bus has a signal
// of that name ("engine_speed"); otherwise "Message.Signal" ("EEC1.EngineSpeed"); and
// when the name is already taken by another bus, "bus.Message.Signal".
// Unit, range (min and max unless both are 0), expected period (the message's
// GenMsgCycleTime) and description (the signal's CM_) come from the DBC.
// Thread contract: called while a project is loaded, on that thread.

#include <string_view>
#include <vector>

#include "adapters/can/decoder.h"
#include "models/expected.h"
#include "models/signal_registry.h"

namespace fovea::adapters::can {

// ids[i] is the SignalId of decoder.signal(i).
models::Expected<std::vector<models::SignalId>> register_bus_signals(
    const Decoder& decoder, std::string_view bus, models::SignalRegistry& registry);

}  // namespace fovea::adapters::can
