#pragma once
// What a control room knows about the edge nodes of one Sparkplug B group, fed with
// the messages the broker delivers (Eclipse Sparkplug 3.0.0, chapter 5: host
// application behaviour). Pure logic: no MQTT, no clock (wall time is passed in), so
// tests and the fuzz target drive it directly; the broker source (broker_source.h)
// wraps it.
// - Discovery (before the engine exists): births are collected; register_signals()
//   turns each born node's numeric metrics into signals NODE.metric.
// - Then: NBIRTH maps the node's aliases to those signals and brings it online; NDATA
//   becomes samples (alias or name; each metric's time and "Quality"); NDEATH with the
//   birth's bdSeq, or a lost broker connection, gives every signal of the node one
//   Bad/no-communication sample; a seq gap (7.2) one Uncertain/last-usable sample, and
//   the data stays Uncertain until the rebirth it asks for.
// - Samples a signal already has (same or older time: an edge sending its last
//   seconds again after a loss) are dropped and counted, unless they are historical
//   (6.4.5 is_historical: store and forward): those go out at once, marked late
//   (models/late_sample.h), for the engine to insert into the past (it leaves out the times
//   a history already holds); they move no node's newest time.
// - TimeBase::Data: samples are held and released in time order across the nodes, up
//   to the oldest "newest time" among the online nodes.
// Thread contract: one thread at a time (the broker source's lock).

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "adapters/sparkplug/bus_config.h"
#include "adapters/sparkplug/payload.h"
#include "models/diagnostic.h"
#include "models/sample.h"
#include "models/signal_registry.h"

namespace fovea::adapters::sparkplug {

struct GroupStats {
    std::uint64_t births = 0;
    std::uint64_t deaths = 0;
    std::uint64_t data_messages = 0;
    std::uint64_t samples = 0;
    std::uint64_t bad_payloads = 0;     // not protobuf, or a time out of range
    std::uint64_t unknown_aliases = 0;  // NDATA metrics no birth named
    std::uint64_t wrong_datatypes = 0;  // a value that does not fit its metric's type
    std::uint64_t unknown_metrics = 0;  // born after the start: not among the signals
    std::uint64_t unknown_nodes = 0;    // messages of nodes not found at the start
    std::uint64_t seq_gaps = 0;
    std::uint64_t rebirth_requests = 0;
    std::uint64_t duplicates = 0;    // samples a signal already had
    std::uint64_t stale_deaths = 0;  // NDEATH of an older session (another bdSeq)
    std::uint64_t historical = 0;    // samples sent late (store and forward)
    std::uint64_t nodes_online = 0;
};

// The signals one node's birth defined (register_signals()).
struct NodeSignals {
    std::string node;
    std::vector<models::SignalId> signals;
};

// What the caller must do after feeding a message.
struct GroupActions {
    std::vector<std::string> rebirth;  // nodes to send NCMD Node Control/Rebirth to
    std::vector<std::string> log;      // state changes and problems, one line each
};

class GroupState {
  public:
    explicit GroupState(SparkplugBusConfig config);

    // Discovery: true once every listed node has been born (without `nodes`: never, the
    // caller waits the discovery time).
    bool all_listed_born() const;
    // Ends discovery: every born node's numeric metrics become signals NODE.metric
    // (source = the bus). Errors (a name taken) go to `diagnostics`.
    void register_signals(models::SignalRegistry& registry, models::Diagnostics& diagnostics);
    // After register_signals(): each node's signals, by node name.
    std::vector<NodeSignals> node_signals() const;

    void on_message(std::string_view topic, std::span<const std::uint8_t> bytes,
                    std::int64_t wall_ns, GroupActions& actions);
    // The broker connection is gone: every online node is offline (Bad).
    void on_connection_lost(std::int64_t wall_ns, GroupActions& actions);
    // (Re)connected after discovery: ask every known node for its birth, since the
    // births it sent while we were away are gone (5.4).
    void on_connected(GroupActions& actions);

    // Moves the samples ready for the engine into `out` (appends).
    void take_ready(std::vector<models::Sample>& out);
    const GroupStats& stats() const { return stats_; }
    const SparkplugBusConfig& config() const { return config_; }

  private:
    struct Slot {
        models::SignalId id;
        DataType type;
    };
    struct Node {
        std::string name;
        std::unordered_map<std::string, models::SignalId> by_name;  // from discovery
        std::unordered_map<std::uint64_t, Slot> by_alias;           // from the last birth
        std::unordered_map<std::string, DataType> type_by_name;
        bool online = false;
        // Found in discovery and not yet born again: its birth and data are among the
        // messages kept meanwhile, so in TimeBase::Data it holds the others back.
        bool birth_due = false;
        bool awaiting_rebirth = false;
        std::uint64_t bd_seq = 0;
        std::uint8_t next_seq = 0;
        std::int64_t newest_t = kNever;
        std::int64_t rebirth_asked_wall = kNever;
        std::deque<models::Sample> held;  // TimeBase::Data
    };
    static constexpr std::int64_t kNever = INT64_MIN;

    Node* node_for(const std::string& name);
    void on_birth(Node& node, const Payload& p, std::int64_t wall_ns, GroupActions& actions);
    void on_death(Node& node, const Payload& p, std::int64_t wall_ns, GroupActions& actions);
    void on_data(Node& node, const Payload& p, std::int64_t wall_ns, GroupActions& actions);
    // The signal and type an NDATA metric is for; nullopt (counted, the first of each kind
    // logged) for a metric no birth named or of another datatype than its birth's.
    std::optional<Slot> slot_of(const Node& node, const Metric& m, GroupActions& actions);
    void ask_rebirth(Node& node, std::int64_t wall_ns, GroupActions& actions);
    // One sample per signal of the node with quality `q` (value NaN when Bad).
    void mark_all(Node& node, models::Quality q, std::int64_t wall_ns);
    void emit(Node& node, const models::Sample& s);
    void release();

    SparkplugBusConfig config_;
    std::map<std::string, Node> nodes_;
    std::map<std::string, Payload> discovered_;  // births seen during discovery
    bool discovering_ = true;
    std::set<std::string> asked_while_discovering_;
    std::vector<std::int64_t> newest_;  // per signal
    std::vector<double> last_value_;    // per signal
    std::vector<models::Sample> ready_;
    GroupStats stats_;
};

}  // namespace fovea::adapters::sparkplug
