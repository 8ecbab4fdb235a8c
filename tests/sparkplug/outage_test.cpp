// Issue #23 item 5 with store and forward (item 3), the control room's half: three
// `fovea edge --buffer` processes replay three logs through one mosquitto into one
// control room, and the broker is killed mid-run and restarted. Not at full speed: an
// edge sends a whole 120 s log in a quarter of a second then (0.8 M samples/s), before
// any trigger a test can watch on a loaded machine; at 10 times real time a log takes
// 12 s, the broker dies soon after the births and is back 1 s later, before the logs
// end (an edge that ends its replay while the broker is away keeps its buffer for its
// next start instead).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <regex>
#include <set>
#include <thread>

#include "tests/sparkplug/fixture.h"

namespace fovea::testing {
namespace {

using namespace std::chrono_literals;

// A number an edge's summary says before `words`; -1 when it says nothing of it.
long long reported(const std::string& output, const std::string& words) {
    std::smatch m;
    if (!std::regex_search(output, m, std::regex("(\\d+) " + words))) return -1;
    return std::stoll(m[1]);
}

double seconds(const std::string& row) {
    return std::stod(field(row, 0));
}

// Rows in time order; rows of one time by signal (their order among signals of one time is
// the engine's arrival order, which a late run changes).
std::vector<std::string> in_time_order(std::vector<std::string> rows) {
    std::stable_sort(rows.begin(), rows.end(), [](const std::string& a, const std::string& b) {
        const double ta = seconds(a), tb = seconds(b);
        return ta != tb ? ta < tb : field(a, 1) < field(b, 1);
    });
    return rows;
}

TEST(ThreeEdgesOutage, BrokerKilledMidRunLosesNothingAndRaisesNoAlarmInThePast) {
    const auto d = scratch() / "outage";
    std::filesystem::create_directories(d);
    Mosquitto broker(d / "broker");
    const std::vector<std::string> nodes = {"a", "b", "c"};
    const auto project = control_room_project(
        d / "ctl.toml", {.url = broker.url(), .nodes = nodes, .extra = "discovery = \"60s\""});
    Process ctl({kFovea, "run", "--headless", project.string(), "--samples",
                 (d / "ctl.csv").string(), "--alarms", (d / "ctl_alarms.csv").string()},
                d / "ctl.out");
    ASSERT_TRUE(ctl.wait_output("sparkplug 'plant': connected to", 20s)) << ctl.output();
    std::vector<std::unique_ptr<Process>> edges;
    for (std::size_t i = 0; i < nodes.size(); ++i)
        edges.push_back(std::make_unique<Process>(
            edge_command(broker.url(), nodes[i],
                         {"--log", demo_log(static_cast<int>(i) + 11, 120).string(), "--speed",
                          "10", "--primary-host", "ctl", "--buffer",
                          (d / ("buffer-" + nodes[i])).string(), "--resend-rate", "200"}),
            d / ("edge-" + nodes[i] + ".out")));
    for (const auto& n : nodes)
        ASSERT_TRUE(ctl.wait_output("node '" + n + "' online", 30s)) << ctl.output();
    // Mid-run: the edges have just begun (their births are in), each 3 s of sending ahead.
    std::this_thread::sleep_for(300ms);
    broker.kill();
    ASSERT_TRUE(ctl.wait_output("lost the broker", 10s)) << ctl.output();
    std::this_thread::sleep_for(1s);
    broker.start();
    std::vector<std::string> edge_out;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        ASSERT_TRUE(edges[i]->wait_for(90s)) << edges[i]->output();
        EXPECT_EQ(edges[i]->exit_code(), 0) << edges[i]->output();
        edge_out.push_back(edges[i]->output());
        EXPECT_TRUE(ctl.wait_output("node '" + nodes[i] + "' offline (NDEATH", 60s))
            << ctl.output();
    }
    EXPECT_EQ(ctl.kill(SIGINT), 0) << ctl.output();
    const auto control = sample_rows(d / "ctl.csv");
    const auto journal = csv_rows(d / "ctl_alarms.csv");

    std::size_t nodes_cut_mid_run = 0, gap_alarms_left_out = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const std::string& node = nodes[i];
        SCOPED_TRACE("node " + node + "\n" + edge_out[i]);
        const Direct direct =
            direct_replay(demo_log(static_cast<int>(i) + 11, 120), "outage-" + node);
        ASSERT_GT(direct.samples.size(), 100'000u);
        // The samples: Bad/no-communication rows (the loss, the NDEATH) aside, the log's.
        std::vector<std::string> data;
        double lost_at = -1;
        for (const auto& row : node_samples(control, node)) {
            if (field(row, 4) != "bad/no_communication")
                data.push_back(row);
            else if (lost_at < 0)
                lost_at = seconds(row);
        }
        ASSERT_EQ(data.size(), direct.samples.size());
        EXPECT_EQ(in_time_order(data), in_time_order(direct.samples));

        // The gap: what the edge stored while the broker was away came late, and the
        // journal says so once, with the range and the count.
        const long long stored = reported(edge_out[i], "samples stored");
        const long long resent = reported(edge_out[i], "samples sent from it");
        ASSERT_GT(stored, 0);
        EXPECT_EQ(resent, stored);
        std::vector<std::string> late_rows;
        for (const auto& row : journal)
            if (field(row, 8) == "late_data" &&
                row.find("node '" + node + "'") != std::string::npos)
                late_rows.push_back(row);
        ASSERT_EQ(late_rows.size(), 1u) << slurp(d / "ctl_alarms.csv");
        std::smatch range;
        ASSERT_TRUE(std::regex_search(late_rows[0], range,
                                      std::regex("data from ([0-9.]+) s to ([0-9.]+) s arrived "
                                                 "late \\((\\d+) samples\\)")))
            << late_rows[0];
        const double first = std::stod(range[1]), last = std::stod(range[2]);
        const long long late = std::stoll(range[3]);
        EXPECT_EQ(std::stoll(field(late_rows[0], 5)), late);
        EXPECT_GT(late, 0);
        // Sent historical: the buffer, and what waited in memory for the next birth; what the
        // control room had already is left out.
        EXPECT_LE(late, reported(edge_out[i], "historical"));
        EXPECT_LE(first, last);
        EXPECT_LE(last, direct.end_s);
        if (lost_at < 0) continue;  // no data before the loss: everything came late
        ++nodes_cut_mid_run;
        EXPECT_GE(first, lost_at - 1.0);

        // The alarms: as the direct replay's up to the loss, and none stamped inside the
        // gap at the time of a sample (every sample in it came late and evaluated
        // nothing; a delay that was running at the loss may still run out in it, on the
        // live data time that follows).
        EXPECT_EQ(node_journal(journal, node, lost_at, true),
                  node_journal(direct.journal, node, lost_at, false));
        std::set<std::string> late_times;  // "signal,time" of the samples in the gap
        for (const auto& row : control)
            if (seconds(row) > lost_at && seconds(row) <= last &&
                field(row, 1).rfind(node + ".", 0) == 0)
                late_times.insert(field(row, 1) + "," + field(row, 0));
        EXPECT_GT(late_times.size(), 1000u);
        for (const auto& row : journal) {
            if (field(row, 8) == "late_data" || field(row, 1).rfind(node + ".", 0) != 0) continue;
            EXPECT_EQ(late_times.count(field(row, 1) + "," + field(row, 0)), 0u) << row;
        }
        for (const auto& row : direct.journal)
            gap_alarms_left_out += seconds(row) > lost_at && seconds(row) <= last;
    }
    EXPECT_EQ(nodes_cut_mid_run, nodes.size());
    // The logs raise alarms inside the gaps, so "none stamped" was tested on something.
    EXPECT_GT(gap_alarms_left_out, 0u);
    EXPECT_NE(ctl.output().find("historical"), std::string::npos) << ctl.output();
}

}  // namespace
}  // namespace fovea::testing
