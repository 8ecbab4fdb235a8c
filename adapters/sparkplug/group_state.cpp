#include "adapters/sparkplug/group_state.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "adapters/sparkplug/topic.h"
#include "models/late_sample.h"

namespace fovea::adapters::sparkplug {

using models::Quality;
using models::QualityReason;
using models::Sample;

namespace {

constexpr const char* kBdSeq = "bdSeq";
// A node is asked for its birth at most this often (wall time).
constexpr std::int64_t kRebirthInterval = 1'000'000'000;

// Metrics that are the node's own controls (5.6), not signals.
bool is_control(std::string_view name) {
    return name == kBdSeq || name.starts_with("Node Control/") || name.starts_with("Properties/");
}

std::optional<std::uint64_t> bd_seq_of(const Payload& p) {
    for (const Metric& m : p.metrics)
        if (m.name == kBdSeq) {
            if (const auto* v = std::get_if<std::uint64_t>(&m.value)) return *v;
            if (const auto* v = std::get_if<std::uint32_t>(&m.value)) return *v;
        }
    return std::nullopt;
}

Quality worse(Quality a, Quality b) {
    return static_cast<int>(b.severity) > static_cast<int>(a.severity) ? b : a;
}

}  // namespace

GroupState::GroupState(SparkplugBusConfig config) : config_(std::move(config)) {}

bool GroupState::all_listed_born() const {
    if (config_.nodes.empty()) return false;
    return std::all_of(config_.nodes.begin(), config_.nodes.end(),
                       [&](const std::string& n) { return discovered_.count(n) != 0; });
}

void GroupState::register_signals(models::SignalRegistry& registry,
                                  models::Diagnostics& diagnostics) {
    discovering_ = false;
    for (const auto& [name, birth] : discovered_) {
        Node& node = nodes_[name];
        node.name = name;
        node.birth_due = true;
        for (const Metric& m : birth.metrics) {
            if (m.name.empty() || is_control(m.name)) continue;
            if (!is_numeric(m.datatype)) continue;  // strings, data sets: not a signal
            models::SignalInfo info{.name = name + "." + m.name,
                                    .unit = m.unit.value_or(""),
                                    .source = config_.name,
                                    .expected_period_ns = m.period_ns.value_or(0),
                                    .description = m.description.value_or(""),
                                    .group = name};
            if (m.low) info.min = *m.low;
            if (m.high) info.max = *m.high;
            if (m.datatype == DataType::Boolean) info.min = 0, info.max = 1;
            auto id = registry.add(std::move(info));
            if (!id) {
                diagnostics.error(config_.where, fmt::format("[[bus]] '{}': {}", config_.name,
                                                             id.error().message));
                continue;
            }
            node.by_name.emplace(m.name, *id);
        }
    }
    newest_.assign(registry.size(), kNever);
    last_value_.assign(registry.size(), std::nan(""));
}

std::vector<NodeSignals> GroupState::node_signals() const {
    std::vector<NodeSignals> out;
    for (const auto& [name, node] : nodes_) {
        NodeSignals& n = out.emplace_back(NodeSignals{name, {}});
        for (const auto& [metric, id] : node.by_name) n.signals.push_back(id);
        std::sort(n.signals.begin(), n.signals.end());
    }
    return out;
}

GroupState::Node* GroupState::node_for(const std::string& name) {
    const auto it = nodes_.find(name);
    return it == nodes_.end() ? nullptr : &it->second;
}

void GroupState::on_message(std::string_view topic, std::span<const std::uint8_t> bytes,
                            std::int64_t wall_ns, GroupActions& actions) {
    const auto t = parse_topic(topic);
    if (!t || t->group != config_.group || !t->device.empty()) return;  // devices: not yet
    if (!config_.nodes.empty() &&
        std::find(config_.nodes.begin(), config_.nodes.end(), t->node) == config_.nodes.end())
        return;
    if (t->type == MessageType::NCmd) return;  // our own rebirth requests, or another host's
    auto payload = decode(bytes);
    if (!payload) {
        ++stats_.bad_payloads;
        actions.log.push_back(fmt::format("{}: {}", topic, payload.error()));
        return;
    }
    if (discovering_) {
        if (t->type == MessageType::NBirth) discovered_[t->node] = std::move(*payload);
        // A node that was running before we came: its birth is long gone (5.4).
        if (t->type == MessageType::NData && !discovered_.count(t->node) &&
            asked_while_discovering_.insert(t->node).second) {
            ++stats_.rebirth_requests;
            actions.rebirth.push_back(t->node);
        }
        return;
    }
    Node* node = node_for(t->node);
    if (!node) {
        if (stats_.unknown_nodes++ == 0)
            actions.log.push_back(fmt::format(
                "node '{}' was not born while the control room started; restart it to see its "
                "signals",
                t->node));
        return;
    }
    switch (t->type) {
        case MessageType::NBirth:
            on_birth(*node, *payload, wall_ns, actions);
            break;
        case MessageType::NDeath:
            on_death(*node, *payload, wall_ns, actions);
            break;
        case MessageType::NData:
            on_data(*node, *payload, wall_ns, actions);
            break;
        default:
            break;
    }
    release();
}

void GroupState::on_birth(Node& node, const Payload& p, std::int64_t, GroupActions& actions) {
    ++stats_.births;
    node.by_alias.clear();
    node.type_by_name.clear();
    for (const Metric& m : p.metrics) {
        if (m.name.empty() || is_control(m.name)) continue;
        node.type_by_name[m.name] = m.datatype;
        const auto it = node.by_name.find(m.name);
        if (it == node.by_name.end()) {
            if (is_numeric(m.datatype)) ++stats_.unknown_metrics;
            continue;
        }
        if (m.alias) node.by_alias[*m.alias] = {it->second, m.datatype};
    }
    node.bd_seq = bd_seq_of(p).value_or(0);
    node.next_seq = static_cast<std::uint8_t>(p.seq.value_or(0) + 1);
    node.awaiting_rebirth = false;
    node.birth_due = false;
    if (!node.online) {
        node.online = true;
        ++stats_.nodes_online;
        actions.log.push_back(
            fmt::format("node '{}' online (NBIRTH, bdSeq {})", node.name, node.bd_seq));
    }
}

void GroupState::on_death(Node& node, const Payload& p, std::int64_t wall_ns,
                          GroupActions& actions) {
    const auto bd_seq = bd_seq_of(p);
    if (!node.online || (bd_seq && *bd_seq != node.bd_seq)) {
        ++stats_.stale_deaths;  // 5.3: the death of a session that is already over
        return;
    }
    ++stats_.deaths;
    node.online = false;
    --stats_.nodes_online;
    actions.log.push_back(fmt::format("node '{}' offline (NDEATH, bdSeq {})", node.name,
                                      bd_seq ? std::to_string(*bd_seq) : "none"));
    mark_all(node, Quality::bad(QualityReason::NoCommunication), wall_ns);
}

void GroupState::on_data(Node& node, const Payload& p, std::int64_t wall_ns,
                         GroupActions& actions) {
    ++stats_.data_messages;
    if (!node.online) {
        ask_rebirth(node, wall_ns, actions);  // data from a node we have no birth of
        return;
    }
    // While a rebirth is on its way the numbers are known to be off: one gap, one request.
    if (p.seq && !node.awaiting_rebirth && *p.seq != node.next_seq) {
        ++stats_.seq_gaps;
        actions.log.push_back(
            fmt::format("node '{}': seq {} where {} was due; asking for a rebirth", node.name,
                        *p.seq, node.next_seq));
        mark_all(node, Quality::uncertain(QualityReason::LastUsable), wall_ns);
        node.awaiting_rebirth = true;
        node.rebirth_asked_wall = kNever;  // ask now
        ask_rebirth(node, wall_ns, actions);
    }
    if (p.seq) node.next_seq = static_cast<std::uint8_t>(*p.seq + 1);
    for (const Metric& m : p.metrics) {
        const auto slot = slot_of(node, m, actions);
        if (!slot) continue;
        const auto value =
            m.is_null ? std::optional<double>(std::nan("")) : numeric_value(m.value, slot->type);
        if (!value) {
            if (stats_.wrong_datatypes++ == 0)
                actions.log.push_back(fmt::format(
                    "node '{}': a value that is not the {} its birth said (alias {}); "
                    "counted, further ones are not named",
                    node.name, to_string(slot->type), m.alias ? std::to_string(*m.alias) : m.name));
            continue;
        }
        const std::int64_t t = m.t_ns ? *m.t_ns : p.t_ns.value_or(wall_ns);
        Quality q = m.quality;
        if (node.awaiting_rebirth) q = worse(q, Quality::uncertain(QualityReason::LastUsable));
        if (m.is_historical) {
            // Into the past, by the engine; the live order (newest times, marks) is untouched.
            ++stats_.historical;
            ++stats_.samples;
            ready_.push_back(models::as_late({t, *value, slot->id, q}));
            continue;
        }
        if (t <= newest_[slot->id]) {
            ++stats_.duplicates;
            continue;
        }
        newest_[slot->id] = t;
        last_value_[slot->id] = *value;
        node.newest_t = std::max(node.newest_t, t);
        emit(node, {t, *value, slot->id, q});
    }
}

std::optional<GroupState::Slot> GroupState::slot_of(const Node& node, const Metric& m,
                                                    GroupActions& actions) {
    std::optional<Slot> slot;
    if (m.alias) {
        const auto it = node.by_alias.find(*m.alias);
        if (it != node.by_alias.end()) slot = it->second;
    } else {
        const auto it = node.by_name.find(m.name);
        const auto type = node.type_by_name.find(m.name);
        if (it != node.by_name.end() && type != node.type_by_name.end())
            slot = Slot{it->second, type->second};
    }
    // Named only in the log lines below: not built for every metric of every NDATA.
    const auto which = [&m] {
        return m.alias ? "alias " + std::to_string(*m.alias) : "'" + m.name + "'";
    };
    if (!slot) {
        if (stats_.unknown_aliases++ == 0)
            actions.log.push_back(fmt::format(
                "node '{}': NDATA names a metric ({}) its birth did not; counted, further ones "
                "are not named",
                node.name, which()));
        return std::nullopt;
    }
    if (m.datatype != DataType::Unknown && m.datatype != slot->type) {
        if (stats_.wrong_datatypes++ == 0)
            actions.log.push_back(fmt::format(
                "node '{}': {} sent as {} where its birth said {}; counted, further ones are "
                "not named",
                node.name, which(), to_string(m.datatype), to_string(slot->type)));
        return std::nullopt;
    }
    return slot;
}

void GroupState::ask_rebirth(Node& node, std::int64_t wall_ns, GroupActions& actions) {
    if (node.rebirth_asked_wall != kNever && wall_ns - node.rebirth_asked_wall < kRebirthInterval)
        return;
    node.rebirth_asked_wall = wall_ns;
    ++stats_.rebirth_requests;
    actions.rebirth.push_back(node.name);
}

void GroupState::mark_all(Node& node, Quality q, std::int64_t wall_ns) {
    // Stamped with the node's newest data time, so the mark never goes back in time;
    // live (wall time), at least now. A sample older than the mark that comes later
    // (another signal's, sent behind it) is dropped as one the signal already has: the
    // engine takes each signal's samples in time order.
    if (node.newest_t == kNever) return;  // nothing of it seen yet: nothing to mark
    std::int64_t t = node.newest_t;
    if (config_.time == SparkplugBusConfig::TimeBase::Wall) t = std::max(t, wall_ns);
    for (const auto& [name, id] : node.by_name) {
        newest_[id] = std::max(newest_[id], t);
        emit(node, {t, q.is_bad() ? std::nan("") : last_value_[id], id, q});
    }
}

void GroupState::emit(Node& node, const Sample& s) {
    ++stats_.samples;
    if (config_.time == SparkplugBusConfig::TimeBase::Wall)
        ready_.push_back(s);
    else
        node.held.push_back(s);
}

void GroupState::release() {
    if (config_.time == SparkplugBusConfig::TimeBase::Wall) return;
    // Nothing older can still come from an online node than what it sent last; a node
    // whose birth is due may still send anything.
    std::int64_t watermark = std::numeric_limits<std::int64_t>::max();
    for (const auto& [name, node] : nodes_)
        if (node.online || node.birth_due) watermark = std::min(watermark, node.newest_t);
    while (true) {
        Node* next = nullptr;
        for (auto& [name, node] : nodes_)
            if (!node.held.empty() && node.held.front().t_ns <= watermark &&
                (!next || node.held.front().t_ns < next->held.front().t_ns))
                next = &node;
        if (!next) return;
        ready_.push_back(next->held.front());
        next->held.pop_front();
    }
}

void GroupState::on_connection_lost(std::int64_t wall_ns, GroupActions& actions) {
    for (auto& [name, node] : nodes_) {
        if (!node.online) continue;
        node.online = false;
        --stats_.nodes_online;
        actions.log.push_back(fmt::format("node '{}' offline (broker connection lost)", name));
        mark_all(node, Quality::bad(QualityReason::NoCommunication), wall_ns);
    }
    release();
}

void GroupState::on_connected(GroupActions& actions) {
    if (discovering_) {
        for (const std::string& name : config_.nodes) {
            ++stats_.rebirth_requests;
            asked_while_discovering_.insert(name);
            actions.rebirth.push_back(name);
        }
        return;
    }
    for (auto& [name, node] : nodes_) {
        ++stats_.rebirth_requests;
        node.rebirth_asked_wall = kNever;
        actions.rebirth.push_back(name);
    }
}

void GroupState::take_ready(std::vector<Sample>& out) {
    out.insert(out.end(), ready_.begin(), ready_.end());
    ready_.clear();
}

}  // namespace fovea::adapters::sparkplug
