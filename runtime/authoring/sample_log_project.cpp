#include "runtime/authoring/sample_log_project.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include <fmt/format.h>

#include "adapters/replay/sample_log_format.h"
#include "runtime/authoring/board_placement.h"
#include "runtime/authoring/detail/dbc_notes.h"
#include "runtime/authoring/detail/message_groups.h"
#include "runtime/authoring/instrument_choice.h"

namespace fovea::runtime::authoring {

namespace display = models::display;
namespace fs = std::filesystem;
namespace replay = adapters::replay;
using models::Diagnostics;

namespace {

// What the logs hold of one signal.
struct Seen {
    std::string unit;
    double min = 0.0, max = 0.0;
    bool binary = true;  // every value 0 or 1
    std::size_t values = 0;
};

void add_value(Seen& seen, double value, const std::string& unit) {
    if (seen.unit.empty()) seen.unit = unit;
    if (!std::isfinite(value)) return;  // a Bad sample's NaN says nothing about the range
    seen.min = seen.values == 0 ? value : std::min(seen.min, value);
    seen.max = seen.values == 0 ? value : std::max(seen.max, value);
    seen.binary = seen.binary && (value == 0.0 || value == 1.0);
    ++seen.values;
}

// What a project accepts as a name (read_name(), runtime/project_loader.cpp).
bool valid_signal_name(const std::string& name) {
    return std::all_of(name.begin(), name.end(), [](unsigned char c) {
        return std::isalnum(c) || c == '_' || c == '.' || c == '-';
    });
}

// One log's rows into `signals`; a file that is not a sample log is an error.
void survey(const fs::path& file, std::map<std::string, Seen>& signals, Diagnostics& errors) {
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        errors.error(file.string(), 0, 0,
                     fs::exists(file) ? "cannot read the file" : "no such file");
        return;
    }
    std::string line;
    std::vector<std::string> fields;
    std::vector<int> columns;
    std::size_t field_count = 0;
    for (int number = 1; std::getline(in, line); ++number) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (number == 1) {
            if (const auto count = replay::sample_log_fields(line)) {
                field_count = *count;
                continue;
            }
            errors.error(file.string(), 1, 1,
                         fmt::format("not a Fovea sample log: the first line must be \"{}\" or "
                                     "\"{}\"",
                                     replay::kSampleLogHeader, replay::kSampleLogArrivalHeader));
            return;
        }
        if (!replay::split_csv(line, fields, columns) || fields.size() != field_count ||
            fields[replay::kSignalColumn].empty())
            continue;
        const std::string& v = fields[replay::kValueColumn];
        double value = 0.0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), value);
        if (ec != std::errc{} || end != v.data() + v.size()) continue;
        // A name a project cannot declare is left to the replay, which reports its rows.
        if (!valid_signal_name(fields[replay::kSignalColumn])) continue;
        add_value(signals[fields[replay::kSignalColumn]], value, fields[replay::kUnitColumn]);
    }
}

models::SignalConfig signal_table(const std::string& name, const Seen& seen,
                                  const std::string& logs) {
    models::SignalConfig s;
    s.name = name;
    if (!seen.unit.empty()) s.unit = seen.unit;
    const auto [lo, hi] = detail::observed_range(seen.min, seen.max);
    s.min = lo;
    s.max = hi;
    s.description = fmt::format("as logged in {}", logs);
    return s;
}

display::GroupConfig prefix_group(const std::string& prefix, const std::vector<std::string>& names,
                                  const std::map<std::string, Seen>& signals,
                                  std::set<std::string>& taken) {
    display::GroupConfig g;
    g.caption = prefix.empty() ? "signals" : prefix;
    g.name = detail::group_name(g.caption, taken);
    std::vector<SignalNature> natures;
    for (const std::string& name : names) {
        const Seen& seen = signals.at(name);
        g.signals.push_back(name);
        // The rest of the name: the prefix is the caption already.
        g.labels.push_back(prefix.empty() ? name : name.substr(prefix.size() + 1));
        // Only ever 0 or 1 and without a unit: a state (a duty cycle in % that stayed 0
        // is still a number).
        natures.push_back({.bits = seen.binary && seen.unit.empty() ? 1 : 0, .unit = seen.unit});
    }
    if (g.labels == g.signals) g.labels.clear();
    set_chosen_levels(g, natures);
    return g;
}

}  // namespace

std::string signal_prefix(const std::string& name) {
    if (const auto dot = name.rfind('.'); dot != std::string::npos && dot > 0)
        return name.substr(0, dot);
    if (const auto underscore = name.find('_');
        underscore != std::string::npos && underscore > 0 && underscore + 1 < name.size())
        return name.substr(0, underscore);
    return {};
}

models::Expected<Project, Diagnostics> project_from_sample_logs(const std::vector<fs::path>& logs,
                                                                const fs::path& file) {
    Diagnostics errors;
    std::map<std::string, Seen> signals;
    for (const auto& log : logs) survey(log, signals, errors);
    if (errors.has_errors()) return models::unexpected(std::move(errors));
    const std::string names = detail::log_names(logs);
    if (signals.empty()) {
        errors.error(logs.front().string(), 0, 0,
                     "holds no sample: nothing to replay or to put on a board");
        return models::unexpected(std::move(errors));
    }
    Project p;
    p.file = file;
    p.dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
    p.name = file.stem().string();
    p.description = fmt::format("The signals of {}, as logged", names);
    std::map<std::string, std::vector<std::string>> by_prefix;  // sorted: a stable board
    for (const auto& [name, seen] : signals) {
        p.signals.push_back(signal_table(name, seen, names));
        by_prefix[signal_prefix(name)].push_back(name);
    }
    std::set<std::string> taken;
    for (const auto& [prefix, members] : by_prefix)
        if (!prefix.empty()) p.groups.push_back(prefix_group(prefix, members, signals, taken));
    if (const auto rest = by_prefix.find(""); rest != by_prefix.end())
        p.groups.push_back(prefix_group("", rest->second, signals, taken));
    const std::size_t blocks[] = {p.groups.size()};
    anchor_groups(p, blocks, Canvas{});
    p.board_generated = true;
    return p;
}

}  // namespace fovea::runtime::authoring
