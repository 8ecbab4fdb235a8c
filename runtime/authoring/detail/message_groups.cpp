#include "runtime/authoring/detail/message_groups.h"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "runtime/authoring/bookkeeping.h"
#include "runtime/authoring/instrument_choice.h"

namespace fovea::runtime::authoring::detail {

namespace can = adapters::can;
namespace display = models::display;

namespace {

// A message another one of the same ID (or PGN) shadows never decodes.
bool reachable(const can::Decoder& decoder, std::uint32_t index) {
    const auto& m = decoder.message(index);
    can::CanFrame frame;
    frame.id = m.id;
    frame.flags = static_cast<std::uint8_t>((m.extended ? can::CanFrame::kExtended : 0) |
                                            (m.size > 8 ? can::CanFrame::kFd : 0));
    frame.len = static_cast<std::uint8_t>(std::min<std::uint32_t>(m.size, 64));
    return decoder.find(frame) == static_cast<int>(index);
}

}  // namespace

SignalNature nature_of(const can::DbcSignal& s) {
    SignalNature n;
    n.bits = s.type == can::ValueType::Integer ? static_cast<int>(s.length) : 0;
    n.unit = s.unit;
    for (const auto& l : s.labels)
        n.labels.emplace_back(static_cast<double>(l.value) * s.factor + s.offset, l.label);
    return n;
}

std::vector<std::string> registry_names(const can::Decoder& decoder, const std::string& bus,
                                        const models::SignalRegistry& registry) {
    std::vector<std::string> names;
    for (std::uint32_t i = 0; i < decoder.signal_count(); ++i) {
        const auto& s = *decoder.signal(i).def;
        const auto& m = *decoder.signal(i).message;
        std::string found;
        for (const std::string& name :
             {bus + "." + m.name + "." + s.name, m.name + "." + s.name, s.name})
            if (auto id = registry.find(name);
                found.empty() && id && registry.info(*id).source == bus)
                found = name;
        names.push_back(found);
    }
    return names;
}

std::vector<MessagePlan> plan_messages(const can::Decoder& decoder, const LogSurvey* survey,
                                       std::size_t& bookkeeping) {
    std::vector<std::vector<std::uint32_t>> by_message(decoder.message_count());
    for (std::uint32_t i = 0; i < decoder.signal_count(); ++i)
        by_message[decoder.signal(i).message_index].push_back(i);
    std::vector<MessagePlan> plans;
    for (std::uint32_t mi = 0; mi < decoder.message_count(); ++mi) {
        if (!reachable(decoder, mi)) continue;
        if (survey && survey->messages[mi].frames == 0) continue;
        MessagePlan plan{.message = mi, .node = decoder.message(mi).transmitter};
        if (plan.node == "Vector__XXX") plan.node.clear();
        for (std::uint32_t s : by_message[mi]) {
            const auto& def = *decoder.signal(s).def;
            if (def.multiplexor) {
                plan.switches.push_back(def.name);
            } else if (is_bookkeeping(def)) {
                plan.bookkeeping.push_back(def.name);
            } else if (!survey || survey->signals[s].values > 0) {
                plan.shown.push_back(s);
            }
        }
        bookkeeping += plan.bookkeeping.size();
        if (!plan.shown.empty()) plans.push_back(std::move(plan));
    }
    // Node by node (named ones first, by name), then by identifier: the board's blocks.
    std::stable_sort(plans.begin(), plans.end(), [&](const MessagePlan& a, const MessagePlan& b) {
        if (a.node.empty() != b.node.empty()) return b.node.empty();
        if (a.node != b.node) return a.node < b.node;
        return decoder.message(a.message).id < decoder.message(b.message).id;
    });
    return plans;
}

std::string group_name(const std::string& text, std::set<std::string>& taken) {
    std::string base;
    for (unsigned char c : text) base += std::isalnum(c) || c == '_' || c == '-' ? char(c) : '_';
    if (base.empty()) base = "message";
    std::string name = base;
    for (int n = 2; !taken.insert(name).second; ++n) name = fmt::format("{}_{}", base, n);
    return name;
}

display::GroupConfig make_group(const MessagePlan& plan, const can::Decoder& decoder,
                                const std::vector<std::string>& names,
                                std::set<std::string>& taken) {
    const auto& m = decoder.message(plan.message);
    display::GroupConfig g;
    g.name = group_name(m.name, taken);
    g.caption = m.name;
    std::vector<SignalNature> natures;
    for (std::uint32_t s : plan.shown) {
        const auto& def = *decoder.signal(s).def;
        g.signals.push_back(names[s]);
        g.labels.push_back(def.name);
        natures.push_back(nature_of(def));
    }
    if (g.labels == g.signals) g.labels.clear();
    set_chosen_levels(g, natures);
    return g;
}

std::vector<std::size_t> block_sizes(const std::vector<MessagePlan>& plans) {
    std::vector<std::size_t> sizes;
    for (std::size_t i = 0; i < plans.size(); ++i)
        if (i == 0 || plans[i].node != plans[i - 1].node)
            sizes.push_back(1);
        else
            ++sizes.back();
    return sizes;
}

}  // namespace fovea::runtime::authoring::detail
