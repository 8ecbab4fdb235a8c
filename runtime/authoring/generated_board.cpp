#include "runtime/authoring/generated_board.h"

#include <set>
#include <vector>

#include "adapters/can/dbc.h"
#include "adapters/can/decoder.h"
#include "adapters/modbus/register_map.h"
#include "models/scene/obj_loader.h"
#include "runtime/authoring/board_placement.h"
#include "runtime/authoring/detail/message_groups.h"
#include "runtime/authoring/instrument_choice.h"
#include "runtime/session.h"

namespace fovea::runtime::authoring {

namespace can = adapters::can;
namespace display = models::display;
namespace modbus = adapters::modbus;
using models::Diagnostics;

namespace {

// What groups are made of, as they are made: the names taken (groups and anchors share
// them, since each group's anchor is named as the group) and the grid's blocks.
struct Board {
    std::set<std::string> taken;
    std::vector<std::size_t> blocks;
};

bool has_dbc_bus(const Project& p) {
    for (const auto& bus : p.buses)
        if (bus.kind == can::BusConfig::Kind::SocketCan && !bus.dbc.empty()) return true;
    return false;
}

// One group per message that carries data, bus by bus, by sending node.
void add_message_groups(Project& p, const models::SignalRegistry& registry, Board& board) {
    for (const auto& bus : p.buses) {
        if (bus.kind != can::BusConfig::Kind::SocketCan || bus.dbc.empty()) continue;
        std::vector<can::Database> databases;
        for (const auto& path : bus.dbc) {
            Diagnostics ignored;  // the session that built `registry` read these already
            if (auto db = can::load_dbc(path, ignored)) databases.push_back(std::move(*db));
        }
        can::Decoder decoder(std::move(databases), can::DecoderOptions{.j1939 = bus.j1939});
        const auto names = detail::registry_names(decoder, bus.name, registry);
        std::size_t bookkeeping = 0;
        const auto plans = detail::plan_messages(decoder, nullptr, bookkeeping);
        for (const auto& plan : plans)
            p.groups.push_back(detail::make_group(plan, decoder, names, board.taken));
        for (std::size_t size : detail::block_sizes(plans)) board.blocks.push_back(size);
    }
}

int bits_of(modbus::DataType type) {
    switch (type) {
        case modbus::DataType::Bool:
        case modbus::DataType::Bit:
            return 1;
        case modbus::DataType::Int16:
        case modbus::DataType::UInt16:
            return 16;
        case modbus::DataType::Int32:
        case modbus::DataType::UInt32:
            return 32;
        case modbus::DataType::Int64:
        case modbus::DataType::UInt64:
            return 64;
        case modbus::DataType::Float32:
        case modbus::DataType::Float64:
            return 0;
    }
    return 0;
}

SignalNature nature_of(const modbus::PointConfig& point, const modbus::RegisterEntry& origin) {
    SignalNature n{.bits = bits_of(point.type), .unit = origin.unit};
    for (const auto& l : point.labels)
        n.labels.emplace_back(static_cast<double>(l.value) * point.scale + point.offset, l.label);
    return n;
}

display::GroupConfig poll_group(const modbus::DeviceEntry& device,
                                const modbus::ExpandedDevice& map, std::size_t poll,
                                std::set<std::string>& taken) {
    const modbus::PollGroupConfig& group = map.device.polls[poll];
    display::GroupConfig g;
    g.caption = device.device.name + "." + group.name;
    g.name = detail::group_name(g.caption, taken);
    std::vector<SignalNature> natures;
    for (std::size_t i = 0; i < group.points.size(); ++i) {
        const modbus::PointConfig& point = group.points[i];
        const modbus::RegisterEntry& origin = *map.origin[poll][i];
        g.signals.push_back(point.signal);
        // One entry with `count` stands for several registers: its description is theirs
        // in common, so each keeps its own name.
        g.labels.push_back(origin.count == 1 && !origin.description.empty() ? origin.description
                                                                            : point.signal);
        natures.push_back(nature_of(point, origin));
    }
    if (g.labels == g.signals) g.labels.clear();
    set_chosen_levels(g, natures);
    return g;
}

// One group per poll group with points, device by device.
void add_poll_groups(Project& p, Board& board) {
    for (const auto& device : p.devices) {
        const modbus::ExpandedDevice map = modbus::expand_device(device);
        std::size_t added = 0;
        for (std::size_t poll = 0; poll < map.device.polls.size(); ++poll) {
            if (map.device.polls[poll].points.empty()) continue;
            p.groups.push_back(poll_group(device, map, poll, board.taken));
            ++added;
        }
        if (added > 0) board.blocks.push_back(added);
    }
}

models::Expected<Canvas, Diagnostics> canvas_of(const Project& p) {
    Canvas canvas;
    if (!p.model) return canvas;
    auto obj = models::scene::load_obj(*p.model);
    if (!obj) return models::unexpected(std::move(obj).error());
    canvas.kind = Canvas::Kind::Model;
    canvas.model_bounds = obj->mesh.bounds();
    return canvas;
}

}  // namespace

models::Expected<void, Diagnostics> complete_board(Project& project) {
    if (!project.groups.empty()) return {};
    Board board;
    for (const auto& anchor : project.anchors) board.taken.insert(anchor.name);
    if (has_dbc_bus(project)) {
        // The registry names the signals as a session (and a replay) will.
        auto session = Session::create(project, SessionOptions{.sources_from_logs = true});
        if (!session) return models::unexpected(std::move(session).error());
        add_message_groups(project, (*session)->registry(), board);
    }
    add_poll_groups(project, board);
    if (project.groups.empty()) return {};
    auto canvas = canvas_of(project);
    if (!canvas) return models::unexpected(std::move(canvas).error());
    anchor_groups(project, board.blocks, *canvas);
    project.board_generated = true;
    return {};
}

}  // namespace fovea::runtime::authoring
