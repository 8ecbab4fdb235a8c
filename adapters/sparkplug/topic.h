#pragma once
// Sparkplug B topics (Eclipse Sparkplug 3.0.0, 4.1):
// spBv1.0/GROUP/MESSAGE_TYPE/EDGE_NODE[/DEVICE], and Fovea's own topic for an edge's
// alarm journal, fovea/alarms/GROUP/EDGE_NODE, and for its status (outside the Sparkplug namespace,
// which reserves its message types). Pure functions: any thread.

#include <optional>
#include <string>
#include <string_view>

namespace fovea::adapters::sparkplug {

inline constexpr std::string_view kNamespace = "spBv1.0";

enum class MessageType { NBirth, NDeath, NData, NCmd, DBirth, DDeath, DData, DCmd };
std::string_view to_string(MessageType t);  // "NBIRTH", ...

struct Topic {
    std::string group;
    MessageType type = MessageType::NData;
    std::string node;
    std::string device;  // empty for node messages
};

// Nullopt for anything that is not a Sparkplug B node or device topic.
std::optional<Topic> parse_topic(std::string_view topic);
std::string node_topic(std::string_view group, MessageType type, std::string_view node);
// Every message of a group (the control room's subscription).
std::string group_filter(std::string_view group);
std::string alarm_topic(std::string_view group, std::string_view node);
// fovea/status/GROUP/EDGE_NODE: the edge's own events, one CSV row each (a buffer overflow:
// "buffer_overflow,FIRST_S,LAST_S,MESSAGES,SAMPLES", the data time in seconds of what was lost).
std::string status_topic(std::string_view group, std::string_view node);

// Group and node ids are single topic levels (4.1.1): not empty, none of / + #.
bool valid_id(std::string_view id);

}  // namespace fovea::adapters::sparkplug
