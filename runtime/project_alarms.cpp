// [[alarm]]: alarm rules (ISA-18.2), and [alarms]: settings every alarm shares.
// The alarm engine (runtime/alarms/) evaluates them; signal names are checked there,
// once the sources have defined their signals.

#include <cctype>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "runtime/detail/project_sections.h"

namespace fovea::runtime {

namespace detail {

namespace {

bool is_limit_kind(AlarmKind k) {
    return k == AlarmKind::HiHi || k == AlarmKind::Hi || k == AlarmKind::Lo || k == AlarmKind::LoLo;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}

// "vehicle_speed < 3": a signal name, a comparison, a number.
std::optional<SignalCondition> parse_condition(std::string_view text) {
    static constexpr std::pair<std::string_view, SignalCondition::Op> kOps[] = {
        {"<=", SignalCondition::Op::LessEqual}, {">=", SignalCondition::Op::GreaterEqual},
        {"==", SignalCondition::Op::Equal},     {"!=", SignalCondition::Op::NotEqual},
        {"<", SignalCondition::Op::Less},       {">", SignalCondition::Op::Greater}};
    for (const auto& [token, op] : kOps) {
        const auto at = text.find(token);
        if (at == std::string_view::npos) continue;
        const std::string_view name = trim(text.substr(0, at));
        const std::string number(trim(text.substr(at + token.size())));
        if (name.empty() || number.empty()) return std::nullopt;
        for (char c : name)
            if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-'))
                return std::nullopt;
        char* end = nullptr;
        const double value = std::strtod(number.c_str(), &end);
        if (end != number.c_str() + number.size() || !std::isfinite(value)) return std::nullopt;
        SignalCondition c;
        c.signal = std::string(name);
        c.op = op;
        c.value = value;
        return c;
    }
    return std::nullopt;
}

void read_suppression(TomlReader& r, const toml::table& t, const std::string& file,
                      AlarmConfig& a) {
    const auto conditions = r.one_or_more_strings("suppress_when");
    if (!conditions) return;
    const toml::node& node = *t.get("suppress_when");
    for (std::size_t i = 0; i < conditions->size(); ++i) {
        const toml::node& item = node.is_array() ? *node.as_array()->get(i) : node;
        auto c = parse_condition((*conditions)[i]);
        if (!c) {
            r.error(item, fmt::format(
                              "'suppress_when' in {}: \"{}\" is not a condition; write it like "
                              "\"vehicle_speed < 3\" (a signal, one of < <= > >= == !=, a number)",
                              r.what(), (*conditions)[i]));
            continue;
        }
        c->where = location_of(item.source(), file);
        a.suppress_when.push_back(std::move(*c));
    }
    a.suppress_hold_ns = r.duration("suppress_hold").value_or(0);
}

// Keys that only some kinds use; present on another kind, they are an error that says why.
void reject_for_kind(TomlReader& r, const toml::table& t, AlarmKind kind,
                     std::initializer_list<std::string_view> keys) {
    for (std::string_view key : keys) {
        const toml::node* node = t.get(key);
        if (!node) continue;
        // Read it with the getter of its own type, so finish() does not call it unknown too.
        if (node->is_string())
            (void)r.string(key);
        else if (node->is_boolean())
            (void)r.boolean(key);
        else
            (void)r.number(key);
        r.error(*node, fmt::format("'{}' has no meaning for a \"{}\" alarm ({})", key,
                                   to_string(kind), r.what()));
    }
}

void read_kind_specific(TomlReader& r, const toml::table& t, AlarmConfig& a) {
    const bool has_limit = is_limit_kind(a.kind) || a.kind == AlarmKind::RateOfChange ||
                           a.kind == AlarmKind::Deviation;
    if (has_limit) {
        a.limit = r.number("limit", true).value_or(0.0);
        a.deadband = r.number("deadband").value_or(0.0);
        if (a.deadband < 0) r.error(*t.get("deadband"), "'deadband' must not be negative");
        if ((a.kind == AlarmKind::RateOfChange || a.kind == AlarmKind::Deviation) &&
            t.get("limit")) {
            if (a.limit <= 0)
                r.error(*t.get("limit"),
                        fmt::format("'limit' of a \"{}\" alarm must be above zero, got {}",
                                    to_string(a.kind), a.limit));
            else if (a.deadband >= a.limit)
                r.error(*t.get("deadband"),
                        fmt::format("'deadband' ({}) must be smaller than 'limit' ({}), or "
                                    "the alarm could never clear",
                                    a.deadband, a.limit));
        }
    } else {
        reject_for_kind(r, t, a.kind, {"deadband"});
    }
    if (a.kind == AlarmKind::RateOfChange) {
        if (auto d = r.choice("direction", {"either", "rising", "falling"}))
            a.direction = *d == "rising"    ? AlarmConfig::Direction::Rising
                          : *d == "falling" ? AlarmConfig::Direction::Falling
                                            : AlarmConfig::Direction::Either;
        if (auto w = r.duration("window")) {
            if (*w <= 0)
                r.error(*t.get("window"), "'window' of a rate alarm must be longer than zero");
            else
                a.rate_window_ns = *w;
        }
    } else {
        reject_for_kind(r, t, a.kind, {"direction", "window"});
    }
    if (a.kind == AlarmKind::State) {
        const bool has_value = t.get("limit") != nullptr, has_bit = t.get("bit") != nullptr;
        if (has_value == has_bit)
            r.error_here(
                fmt::format("{}: a \"state\" alarm needs exactly one of 'limit' (the value that is "
                            "abnormal) or 'bit' (the bit that is abnormal when set)",
                            r.what()));
        if (has_value) a.limit = r.number("limit").value_or(0.0);
        if (has_bit) {
            const auto bit = r.integer("bit");
            if (bit && (*bit < 0 || *bit > 63))
                r.error(*t.get("bit"), fmt::format("'bit' must be 0 to 63, got {}", *bit));
            else if (bit)
                a.bit = static_cast<int>(*bit);
        }
    } else {
        reject_for_kind(r, t, a.kind, {"bit"});
        if (!has_limit) reject_for_kind(r, t, a.kind, {"limit"});
    }
}

void read_settings(TomlReader& top, Project& p, const LoadContext& ctx) {
    const toml::table* t = top.table("alarms");
    if (!t) return;
    TomlReader r(*t, "[alarms]", ctx.file, ctx.diagnostics);
    AlarmSettings& s = p.alarm_settings;
    if (auto f = r.string("shelving_file"))
        s.shelving_file = ctx.resolve(*t->get("shelving_file"), "shelving_file", *f).value_or("");
    auto positive_duration = [&](std::string_view key, std::int64_t& out) {
        if (auto d = r.duration(key)) {
            if (*d <= 0)
                r.error(*t->get(key),
                        fmt::format("'{}' in [alarms] must be longer than zero", key));
            else
                out = *d;
        }
    };
    auto count = [&](std::string_view key, int& out) {
        if (auto n = r.integer(key)) {
            if (*n < 1 || *n > 1'000'000)
                r.error(*t->get(key), fmt::format("'{}' in [alarms] must be 1 to 1000000", key));
            else
                out = static_cast<int>(*n);
        }
    };
    positive_duration("max_shelve", s.max_shelve_ns);
    positive_duration("kpi_window", s.kpi_window_ns);
    count("flood_start", s.flood_start);
    count("flood_end", s.flood_end);
    if (s.flood_end > s.flood_start + 1 && t->get("flood_end"))
        r.error(*t->get("flood_end"),
                fmt::format("'flood_end' ({}) must not exceed 'flood_start' + 1 ({}): a "
                            "flood could end the moment it began",
                            s.flood_end, s.flood_start + 1));
    count("chatter_count", s.chatter_count);
    positive_duration("chatter_window", s.chatter_window_ns);
    positive_duration("standing_after", s.standing_after_ns);
    r.finish();
}

}  // namespace

void read_alarms(TomlReader& top, Project& p, const LoadContext& ctx) {
    read_settings(top, p, ctx);
    UniqueNames names("alarm", ctx);
    for (const toml::table* t : top.tables("alarm")) {
        TomlReader r(*t, "[[alarm]]", ctx.file, ctx.diagnostics);
        AlarmConfig a;
        a.where = r.where();
        a.name = read_name(r, "alarm");
        const auto kind = r.choice(
            "kind", {"hihi", "hi", "lo", "lolo", "rate", "deviation", "state", "stale", "bad"},
            true);
        if (kind) a.kind = *alarms::parse_alarm_kind(*kind);
        a.signals = r.one_or_more_strings("signal", true).value_or(std::vector<std::string>{});
        if (a.kind == AlarmKind::Deviation && !a.signals.empty() && a.signals.size() < 3)
            r.error_here(
                fmt::format("{}: a deviation alarm needs at least three redundant signals, got {}",
                            r.what(), a.signals.size()));
        if (a.kind != AlarmKind::Deviation && a.signals.size() > 1)
            r.error_here(fmt::format("{}: kind \"{}\" watches one signal, got {}", r.what(),
                                     to_string(a.kind), a.signals.size()));
        if (kind) read_kind_specific(r, *t, a);
        a.on_delay_ns = r.duration("on_delay").value_or(0);
        a.off_delay_ns = r.duration("off_delay").value_or(0);
        a.realarm_ns = r.duration("realarm").value_or(0);
        if (auto pr = r.choice("priority", {"critical", "high", "medium", "low"}))
            a.priority = *models::parse_rule_priority(*pr);
        a.message = r.string("message").value_or("");
        read_suppression(r, *t, ctx.file, a);
        a.out_of_service = r.boolean("out_of_service").value_or(false);
        if (!a.name.empty()) names.add(a.name, a.where);
        r.finish();
        p.alarms.push_back(std::move(a));
    }
}

}  // namespace detail
}  // namespace fovea::runtime
