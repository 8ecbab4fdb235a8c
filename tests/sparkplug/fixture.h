#pragma once
// What the broker tests share: the demo's logs, the projects of a control room, the
// `fovea` command lines, and reading what they wrote.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "tests/sparkplug/peers.h"
#include "tests/support/files.h"

namespace fovea::testing {

inline const std::string kFovea = FOVEA_BIN;
inline const std::filesystem::path kSource = FOVEA_SOURCE_DIR;
inline const std::filesystem::path kDemo = kSource / "models/demo/demo.toml";

// This process's folder for logs, projects and CSVs; removed when the tests exit.
inline std::filesystem::path scratch() {
    static const TempDir dir("sparkplug");
    return dir.path();
}

// The demo drive of `seconds` with scenario seed `seed`, as `fovea sim` writes it.
inline std::filesystem::path demo_log(int seed, int seconds) {
    const auto path =
        scratch() / ("demo-" + std::to_string(seed) + "-" + std::to_string(seconds) + ".log");
    if (!std::filesystem::exists(path)) {
        Process sim({kFovea, "sim", "--seed", std::to_string(seed), "--for",
                     std::to_string(seconds) + "s", "--out", path.string()},
                    scratch() / "sim.out");
        EXPECT_EQ(sim.wait(), 0) << sim.output();
    }
    return path;
}

// The demo's [[alarm]] tables again, for node `node` of a control room: names get
// "NODE_", signals "NODE." (also in suppress_when), so the control room raises what
// the edge raises.
inline std::string alarms_for_node(const std::string& node) {
    const std::string demo = slurp(kDemo);
    std::string out;
    bool in_alarm = false;
    std::istringstream lines(demo);
    for (std::string line; std::getline(lines, line);) {
        if (line.starts_with("[")) in_alarm = line == "[[alarm]]";
        if (!in_alarm) continue;
        if (line.starts_with("name = \""))
            line = "name = \"" + node + "_" + line.substr(8);
        else if (line.starts_with("signal = ") || line.starts_with("suppress_when = "))
            line = std::regex_replace(line, std::regex("\"([a-z])"), "\"" + node + ".$1");
        out += line + "\n";
    }
    return out;
}

struct ControlRoom {
    std::string url;
    std::vector<std::string> nodes;
    std::string time = "data";
    std::string extra;  // more [[bus]] keys
    bool alarms = true;
};

inline std::filesystem::path control_room_project(const std::filesystem::path& file,
                                                  const ControlRoom& c) {
    std::string nodes;
    for (const auto& n : c.nodes) nodes += (nodes.empty() ? "\"" : ", \"") + n + "\"";
    std::string text =
        "[project]\nname = \"control room\"\nhistory = \"10min\"\n\n[[bus]]\n"
        "name = \"plant\"\nkind = \"sparkplug\"\nbroker = \"" +
        c.url + "\"\ngroup = \"fleet\"\nnodes = [" + nodes + "]\nhost_id = \"ctl\"\ntime = \"" +
        c.time + "\"\n" + c.extra + "\n";
    if (c.alarms)
        for (const auto& n : c.nodes) text += alarms_for_node(n);
    write_text(file, text);
    return file;
}

// Rows of a CSV that fovea wrote, without the header.
inline std::vector<std::string> csv_rows(const std::filesystem::path& file) {
    std::vector<std::string> rows;
    std::istringstream in(slurp(file));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line))
        if (!line.empty()) rows.push_back(line);
    return rows;
}

inline std::string field(const std::string& row, std::size_t index) {
    std::size_t begin = 0;
    for (std::size_t i = 0; i < index; ++i) begin = row.find(',', begin) + 1;
    return row.substr(begin, row.find(',', begin) - begin);
}

// The rows of a control room's sample log without their arrival field (a session with a
// Sparkplug bus writes it: adapters/replay/sample_log_format.h), as a direct replay writes
// them. Names no quoted field: the demo's rows have none.
inline std::vector<std::string> sample_rows(const std::filesystem::path& file) {
    std::string header;
    std::getline(std::ifstream(file), header);
    std::vector<std::string> rows = csv_rows(file);
    const bool arrival = header == "time,signal,value,unit,quality,arrival";
    if (arrival)
        for (auto& row : rows) row.erase(row.rfind(','));
    return rows;
}

// The rows of node `node` in a control room's samples, "NODE." taken off the signal.
inline std::vector<std::string> node_samples(const std::vector<std::string>& rows,
                                             const std::string& node) {
    std::vector<std::string> out;
    const std::string prefix = node + ".";
    for (const auto& row : rows) {
        const auto comma = row.find(',');
        if (row.compare(comma + 1, prefix.size(), prefix) == 0)
            out.push_back(row.substr(0, comma + 1) + row.substr(comma + 1 + prefix.size()));
    }
    return out;
}

// The journal rows of node `node` before `before_s`, prefixes taken off; flood rows
// (the whole control room's) left out.
inline std::vector<std::string> node_journal(const std::vector<std::string>& rows,
                                             const std::string& node, double before_s,
                                             bool prefixed) {
    std::vector<std::string> out;
    for (std::string row : rows) {
        if (std::stod(field(row, 0)) >= before_s) continue;
        const std::string event = field(row, 8);
        if (event == "flood_start" || event == "flood_end" || event == "first_out") continue;
        if (prefixed) {
            if (field(row, 1).rfind(node + ".", 0) != 0) continue;
            row = std::regex_replace(row, std::regex("," + node + "[._]"), ",");
        }
        out.push_back(row);
    }
    return out;
}

// `fovea replay` of the edge's project and log: what the control room must see.
struct Direct {
    std::vector<std::string> samples, journal;
    double end_s = 0;  // the last sample's time
};

inline Direct direct_replay(const std::filesystem::path& log, const std::string& name) {
    const auto dir = scratch() / ("direct-" + name);
    std::filesystem::create_directories(dir);
    Process replay(
        {kFovea, "replay", kDemo.string(), "--log", log.string(), "--headless", "--speed", "max",
         "--samples", (dir / "samples.csv").string(), "--alarms", (dir / "alarms.csv").string()},
        dir / "out.txt");
    EXPECT_EQ(replay.wait(), 0) << replay.output();
    Direct d{csv_rows(dir / "samples.csv"), csv_rows(dir / "alarms.csv")};
    if (!d.samples.empty()) d.end_s = std::stod(field(d.samples.back(), 0));
    return d;
}

inline std::vector<std::string> edge_command(const std::string& url, const std::string& node,
                                             std::vector<std::string> more) {
    std::vector<std::string> argv = {kFovea,    "edge",  kDemo.string(), "--broker", url,
                                     "--group", "fleet", "--node",       node};
    argv.insert(argv.end(), more.begin(), more.end());
    return argv;
}

}  // namespace fovea::testing
