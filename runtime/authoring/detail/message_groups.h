#pragma once
// The groups of a CAN bus's messages (authoring's rules, dbc_project.h): which messages
// get one, which of their signals it shows, its levels and its name. Shared by projects
// made from DBC files and by boards generated for projects without [[group]]
// (generated_board.h). Thread contract: pure functions, any thread.

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "adapters/can/decoder.h"
#include "models/display/group_config.h"
#include "models/signal_registry.h"
#include "runtime/authoring/detail/dbc_notes.h"
#include "runtime/authoring/instrument_choice.h"
#include "runtime/authoring/log_survey.h"

namespace fovea::runtime::authoring::detail {

// The registry's name of each decoder signal on bus `bus`: the lookup a replay makes
// (runtime/app/replay_setup.cpp), most specific first.
std::vector<std::string> registry_names(const adapters::can::Decoder& decoder,
                                        const std::string& bus,
                                        const models::SignalRegistry& registry);

// What a DBC signal is, for choose_levels(): its width, value table and unit.
SignalNature nature_of(const adapters::can::DbcSignal& signal);

// The messages that become groups, by sending node (named ones first), then by
// identifier: counters, checksums and multiplexor switches are left off, and with a
// survey the messages and signals the logs never held. `bookkeeping` counts the
// signals left off as counters and checksums.
std::vector<MessagePlan> plan_messages(const adapters::can::Decoder& decoder,
                                       const LogSurvey* survey, std::size_t& bookkeeping);

// A group name from `text` (letters, digits, '_' and '-'), made unique against `taken`
// (and added to it).
std::string group_name(const std::string& text, std::set<std::string>& taken);

// The group of one planned message: caption the message's name, labels its signals'.
models::display::GroupConfig make_group(const MessagePlan& plan,
                                        const adapters::can::Decoder& decoder,
                                        const std::vector<std::string>& names,
                                        std::set<std::string>& taken);

// How many consecutive plans share a sending node: the board's blocks.
std::vector<std::size_t> block_sizes(const std::vector<MessagePlan>& plans);

}  // namespace fovea::runtime::authoring::detail
