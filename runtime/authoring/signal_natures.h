#pragma once
// What `fovea new` knows of signals a session already decodes, for choose_levels()
// (instrument_choice.h) when edit mode makes a group of them (a merge of two groups,
// issue #20 item 5): a CAN signal's width, value table and unit from the DBCs of the
// project's SocketCAN buses, found by the names a session gives them
// (detail::registry_names); any other signal's unit from the registry (its width and
// value table unknown: numeric).
// Thread contract: one thread at a time (reads the DBC files).

#include <span>
#include <string>
#include <vector>

#include "models/signal_registry.h"
#include "runtime/authoring/instrument_choice.h"
#include "runtime/project.h"

namespace fovea::runtime::authoring {

// One nature per name of `signals`, in their order.
std::vector<SignalNature> signal_natures(const Project& project,
                                         const models::SignalRegistry& registry,
                                         std::span<const std::string> signals);

}  // namespace fovea::runtime::authoring
