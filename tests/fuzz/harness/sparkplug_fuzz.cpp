// libFuzzer harness: whatever a broker delivers, the control room's group state must
// take it without a crash, count what it refuses, and hand the engine only samples of
// known signals whose times never go back per signal.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "adapters/sparkplug/group_state.h"
#include "adapters/sparkplug/topic.h"
#include "models/late_sample.h"

namespace sp = fovea::adapters::sparkplug;

namespace {

// One node born with two Double metrics, bound as the control room binds it.
struct World {
    fovea::models::SignalRegistry registry;
    sp::GroupState state{{.name = "plant",
                          .group = "g",
                          .nodes = {"n"},
                          .time = sp::SparkplugBusConfig::TimeBase::Data}};
    World() {
        sp::Payload birth{.seq = 0};
        birth.metrics.push_back(
            {.name = "bdSeq", .datatype = sp::DataType::Int64, .value = std::uint64_t{0}});
        birth.metrics.push_back({.name = "p", .alias = 0, .datatype = sp::DataType::Double});
        birth.metrics.push_back({.name = "q", .alias = 1, .datatype = sp::DataType::Int32});
        const std::string wire = sp::encode(birth);
        const std::span<const std::uint8_t> bytes(
            reinterpret_cast<const std::uint8_t*>(wire.data()), wire.size());
        sp::GroupActions actions;
        state.on_message("spBv1.0/g/NBIRTH/n", bytes, 0, actions);
        fovea::models::Diagnostics diagnostics;
        state.register_signals(registry, diagnostics);
        state.on_message("spBv1.0/g/NBIRTH/n", bytes, 0, actions);
    }
};

}  // namespace

// One input is a sequence of messages to a fresh world, so every crash reproduces from
// its input alone: [topic byte][length byte][payload], again and again. The topic byte
// picks the message type (0xFF also loses the broker connection after it).
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    World world;
    static const char* topics[] = {"spBv1.0/g/NBIRTH/n", "spBv1.0/g/NDATA/n", "spBv1.0/g/NDEATH/n",
                                   "spBv1.0/g/NDATA/other"};
    std::vector<std::int64_t> newest(world.registry.size(), INT64_MIN);
    std::vector<fovea::models::Sample> out;
    std::int64_t wall = 1'000;
    for (std::size_t at = 0; at + 2 <= size;) {
        const std::uint8_t kind = data[at];
        const std::size_t length = std::min<std::size_t>(data[at + 1], size - at - 2);
        sp::GroupActions actions;
        world.state.on_message(topics[kind % 4], {data + at + 2, length}, wall += 1'000, actions);
        if (kind == 0xFF) world.state.on_connection_lost(wall, actions);
        at += 2 + length;
        out.clear();
        world.state.take_ready(out);
        for (const auto& marked : out) {
            const fovea::models::Sample s = fovea::models::without_late_bit(marked);
            if (s.signal >= world.registry.size()) std::abort();
            // Historical samples (store and forward) go into the past by design.
            if (fovea::models::is_late(marked)) continue;
            if (s.t_ns < newest[s.signal]) std::abort();  // a live signal's time went back
            newest[s.signal] = s.t_ns;
        }
    }
    return 0;
}
