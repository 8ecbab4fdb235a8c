// The second pass of DBC loading: attributes (with their BA_DEF_DEF_ defaults),
// multiplexing (simple "mN" and SG_MUL_VAL_), long names, layout checks; and the
// public entry points of dbc.h.

#include <algorithm>
#include <bitset>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "adapters/can/dbc.h"
#include "adapters/can/detail/dbc_parser.h"

namespace fovea::adapters::can {

const DbcMessage* Database::find_message(std::string_view name) const {
    for (const auto& m : messages)
        if (m.name == name) return &m;
    return nullptr;
}

Database parse_dbc(std::string_view text, const std::string& file,
                   models::Diagnostics& diagnostics) {
    return detail::DbcParser(text, file, diagnostics).run();
}

std::optional<Database> load_dbc(const std::filesystem::path& path,
                                 models::Diagnostics& diagnostics) {
    // A folder opens as a stream and reads as an empty DBC: refused by name.
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        diagnostics.error(path.string(), 0, 0, "is a folder, not a DBC file");
        return std::nullopt;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        diagnostics.error(path.string(), 0, 0,
                          fmt::format("cannot read the DBC file: {}", std::strerror(errno)));
        return std::nullopt;
    }
    std::ostringstream content;
    content << in.rdbuf();
    return parse_dbc(content.str(), path.string(), diagnostics);
}

}  // namespace fovea::adapters::can

namespace fovea::adapters::can::detail {

void DbcParser::finish() {
    for (const auto& ref : mux_refs_) {
        auto& m = db_.messages[static_cast<std::size_t>(ref.message)];
        const int si = signal_index(m, ref.signal);
        const int sw = signal_index(m, ref.multiplexor);
        if (si < 0 || sw < 0) {
            warning(ref.where, fmt::format("SG_MUL_VAL_: message '{}' has no signal '{}'", m.name,
                                           si < 0 ? ref.signal : ref.multiplexor));
            continue;
        }
        if (!m.signals[static_cast<std::size_t>(sw)].multiplexor) {
            warning(ref.where,
                    fmt::format("SG_MUL_VAL_: '{}' is not a multiplexor (M) in message '{}'",
                                ref.multiplexor, m.name));
            continue;
        }
        auto& s = m.signals[static_cast<std::size_t>(si)];
        if (s.mux_switch != sw) s.mux_ranges.clear();
        s.mux_switch = sw;
        s.mux_ranges.insert(s.mux_ranges.end(), ref.ranges.begin(), ref.ranges.end());
    }
    for (std::size_t i = 0; i < db_.messages.size(); ++i)
        finish_message(db_.messages[i], extra_[i], static_cast<int>(i));

    auto protocol = db_.attributes.find("ProtocolType");
    std::string protocol_text;
    if (protocol != db_.attributes.end())
        protocol_text = protocol->second.text;
    else if (auto d = attribute_defs_.find("ProtocolType");
             d != attribute_defs_.end() && d->second.default_value)
        protocol_text = d->second.default_value->text;
    db_.j1939 = protocol_text == "J1939";
    for (const auto& [name, def] : attribute_defs_)
        if (def.object.empty() && def.default_value && !db_.attributes.contains(name))
            db_.attributes[name] = *def.default_value;

    if (!node_long_names_.empty()) {
        auto rename = [&](std::string& n) {
            if (auto it = node_long_names_.find(n); it != node_long_names_.end()) n = it->second;
        };
        for (auto& n : db_.nodes) rename(n);
        for (auto& m : db_.messages) {
            rename(m.transmitter);
            for (auto& s : m.signals)
                for (auto& r : s.receivers) rename(r);
        }
    }
}

void DbcParser::finish_message(DbcMessage& m, MessageExtra& extra, int index) {
    (void)index;
    auto attribute = [&](std::string_view name) -> std::optional<DbcAttributeValue> {
        if (auto it = extra.attributes.find(name); it != extra.attributes.end()) return it->second;
        if (auto d = attribute_defs_.find(name); d != attribute_defs_.end())
            return d->second.default_value;
        return std::nullopt;
    };
    // In ms; one beyond what int64 nanoseconds hold (292 years) is no cycle time either.
    if (auto cycle = attribute("GenMsgCycleTime");
        cycle && cycle->number && *cycle->number > 0 && *cycle->number < 9e12)
        m.cycle_time_ns = static_cast<std::int64_t>(*cycle->number * 1e6);
    if (auto format = attribute("VFrameFormat")) {
        m.fd = format->text.ends_with("_FD");
        m.j1939 = format->text == "J1939PG";
    }
    if (m.size > 8) m.fd = true;
    // Senders: the BO_ transmitter, then the other BO_TX_BU_ nodes (as cantools lists them).
    if (!m.transmitter.empty() && m.transmitter != "Vector__XXX" &&
        std::find(m.senders.begin(), m.senders.end(), m.transmitter) == m.senders.end())
        m.senders.insert(m.senders.begin(), m.transmitter);
    if (auto long_name = attribute("SystemMessageLongSymbol");
        long_name && !long_name->text.empty())
        m.name = long_name->text;

    // Simple multiplexing: "mN" signals hang off the message's top-level "M".
    int top = -1;
    for (std::size_t i = 0; i < m.signals.size(); ++i)
        if (m.signals[i].multiplexor && extra.mux_value[i] < 0) {
            top = static_cast<int>(i);
            break;
        }
    for (std::size_t i = 0; i < m.signals.size(); ++i) {
        auto& s = m.signals[i];
        const int value = extra.mux_value[i];
        if (value < 0 || s.mux_switch >= 0) continue;
        if (top < 0 || top == static_cast<int>(i)) {
            warning_at(
                s.line, s.column,
                fmt::format("signal '{}' of '{}' is multiplexed (m{}) but the message has no "
                            "multiplexor (M); it is decoded as always present",
                            s.name, m.name, value));
            continue;
        }
        s.mux_switch = top;
        s.mux_ranges = {{static_cast<std::uint64_t>(value), static_cast<std::uint64_t>(value)}};
    }
    // A switch chain must end at a top-level signal.
    for (auto& s : m.signals) {
        int at = s.mux_switch;
        std::size_t steps = 0;
        while (at >= 0 && steps <= m.signals.size())
            at = m.signals[static_cast<std::size_t>(at)].mux_switch, ++steps;
        if (at >= 0) {
            warning_at(s.line, s.column,
                       fmt::format("the multiplexors of '{}' in '{}' form a loop; it is decoded as "
                                   "always present",
                                   s.name, m.name));
            s.mux_switch = -1;
            s.mux_ranges.clear();
        }
    }
    for (auto& s : m.signals) {
        if (auto it = extra.signal_attributes.find(s.name); it != extra.signal_attributes.end())
            s.attributes = std::move(it->second);
        if (auto it = extra.signal_long_names.find(s.name); it != extra.signal_long_names.end())
            s.name = it->second;
    }
    check_layout(m);
}

void DbcParser::check_layout(const DbcMessage& m) {
    std::vector<std::bitset<512>> bits(m.signals.size());
    for (std::size_t i = 0; i < m.signals.size(); ++i) {
        const auto& s = m.signals[i];
        int outside = -1;
        for_each_bit(s, [&](int pos) {
            bits[i].set(static_cast<std::size_t>(pos));
            if (pos >= static_cast<int>(m.size * 8) && outside < 0) outside = pos;
            return true;
        });
        if (outside >= 0)
            warning_at(s.line, s.column,
                       fmt::format("signal '{}' (bit {}) does not fit in the {}-byte message '{}'; "
                                   "frames decode it only when they are long enough",
                                   s.name, outside, m.size, m.name));
    }
    // Two signals never coexist when, at some switch both hang off (directly or through
    // other switches), they need disjoint values of it.
    auto chain = [&](const DbcSignal& s) {
        std::vector<std::pair<int, const DbcSignal*>> c;  // (switch, the signal that hangs off it)
        const DbcSignal* at = &s;
        while (at->mux_switch >= 0 && c.size() <= m.signals.size()) {
            c.emplace_back(at->mux_switch, at);
            at = &m.signals[static_cast<std::size_t>(at->mux_switch)];
        }
        return c;
    };
    auto disjoint = [](const DbcSignal& a, const DbcSignal& b) {
        for (const auto& [alo, ahi] : a.mux_ranges)
            for (const auto& [blo, bhi] : b.mux_ranges)
                if (alo <= bhi && blo <= ahi) return false;
        return true;
    };
    auto exclusive = [&](const DbcSignal& a, const DbcSignal& b) {
        for (const auto& [sa, via_a] : chain(a))
            for (const auto& [sb, via_b] : chain(b))
                if (sa == sb && disjoint(*via_a, *via_b)) return true;
        return false;
    };
    // One warning per message: generated DBCs overlap group signals by design.
    std::size_t overlaps = 0;
    std::string first;
    int line = 0, column = 0;
    for (std::size_t i = 0; i < m.signals.size(); ++i)
        for (std::size_t j = i + 1; j < m.signals.size(); ++j) {
            const auto common = bits[i] & bits[j];
            if (common.none() || exclusive(m.signals[i], m.signals[j])) continue;
            if (overlaps++ == 0) {
                std::size_t bit = 0;
                while (!common.test(bit)) ++bit;
                first = fmt::format("signals '{}' and '{}' of message '{}' overlap (bit {})",
                                    m.signals[i].name, m.signals[j].name, m.name, bit);
                line = m.signals[j].line, column = m.signals[j].column;
            }
        }
    if (overlaps == 1) warning_at(line, column, first);
    if (overlaps > 1)
        warning_at(line, column,
                   fmt::format("{}, and {} more overlapping pairs", first, overlaps - 1));
}

}  // namespace fovea::adapters::can::detail
