// Issue #23 item 2, a replay of a recorded control-room session: an edge with --buffer
// replays a log through mosquitto, the broker is killed mid-run and restarted, and the
// control room records --samples and --alarms while the backlog comes in late. `fovea
// replay` of that sample log, with the control room's alarms and the nodes' signals
// declared, gives the same journal, late_data rows included (count, times, ranges), and
// writes the same samples again, the late ones marked late where they arrived.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include <fmt/format.h>

#include "adapters/sim/demo_vehicle.h"
#include "tests/sparkplug/fixture.h"

namespace fovea::testing {
namespace {

using namespace std::chrono_literals;

// What node `node`'s birth told the control room, as [[signal]] tables: a replay has no
// broker and no births (docs/deployment.md).
std::string node_signal_tables(const std::string& node) {
    std::string out;
    for (const auto& s : adapters::sim::demo_signals())
        out += fmt::format(
            "[[signal]]\nname = \"{}.{}\"\nunit = \"{}\"\nmin = {}\nmax = {}\n"
            "period = \"{}ns\"\n\n",
            node, s.name, s.unit, s.min, s.max, s.period_ns);
    return out;
}

std::vector<std::string> rows_of_event(const std::vector<std::string>& journal,
                                       const std::string& event) {
    std::vector<std::string> out;
    for (const auto& row : journal)
        if (field(row, 8) == event) out.push_back(row);
    return out;
}

TEST(RecordedControlRoom, AReplayOfItsSamplesGivesTheLateDataRowsAndAlarmsItGaveLive) {
    const auto d = scratch() / "replay-late";
    std::filesystem::create_directories(d);
    Mosquitto broker(d / "broker");
    const ControlRoom room{.url = broker.url(), .nodes = {"a"}, .extra = "discovery = \"60s\""};
    const auto project = control_room_project(d / "ctl.toml", room);
    Process ctl({kFovea, "run", "--headless", project.string(), "--samples",
                 (d / "ctl.csv").string(), "--alarms", (d / "ctl_alarms.csv").string()},
                d / "ctl.out");
    ASSERT_TRUE(ctl.wait_output("sparkplug 'plant': connected to", 20s)) << ctl.output();
    Process edge(
        edge_command(broker.url(), "a",
                     {"--log", demo_log(21, 120).string(), "--speed", "10", "--primary-host", "ctl",
                      "--buffer", (d / "buffer").string(), "--resend-rate", "200"}),
        d / "edge.out");
    ASSERT_TRUE(ctl.wait_output("node 'a' online", 30s)) << ctl.output();
    std::this_thread::sleep_for(300ms);
    broker.kill();
    ASSERT_TRUE(ctl.wait_output("lost the broker", 10s)) << ctl.output();
    std::this_thread::sleep_for(1s);
    broker.start();
    ASSERT_TRUE(edge.wait_for(90s)) << edge.output();
    EXPECT_EQ(edge.exit_code(), 0) << edge.output();
    EXPECT_TRUE(ctl.wait_output("node 'a' offline (NDEATH", 60s)) << ctl.output();
    EXPECT_EQ(ctl.kill(SIGINT), 0) << ctl.output();

    const auto live_journal = csv_rows(d / "ctl_alarms.csv");
    const auto live_late = rows_of_event(live_journal, "late_data");
    ASSERT_EQ(live_late.size(), 1u) << slurp(d / "ctl_alarms.csv");
    // The rows the late_data row counts are the ones marked late in the recording.
    const std::string recorded = slurp(d / "ctl.csv");
    ASSERT_TRUE(recorded.starts_with("time,signal,value,unit,quality,arrival\n"));
    std::size_t marked = 0;
    for (const auto& row : csv_rows(d / "ctl.csv")) marked += row.ends_with(",late");
    EXPECT_GT(marked, 1000u);
    EXPECT_EQ(std::stoull(field(live_late[0], 5)), marked) << live_late[0];

    write_text(d / "replay.toml", slurp(project) + node_signal_tables("a"));
    Process replay({kFovea, "replay", (d / "replay.toml").string(), "--log",
                    (d / "ctl.csv").string(), "--headless", "--speed", "max", "--samples",
                    (d / "replay.csv").string(), "--alarms", (d / "replay_alarms.csv").string()},
                   d / "replay.out");
    ASSERT_EQ(replay.wait(), 0) << replay.output();
    const auto replayed_journal = csv_rows(d / "replay_alarms.csv");
    EXPECT_EQ(rows_of_event(replayed_journal, "late_data"), live_late);
    EXPECT_GT(live_journal.size(), live_late.size());  // alarms too, not only the gap
    EXPECT_EQ(replayed_journal, live_journal);
    // Every sample again, in the order the live engine took them, late ones as late.
    EXPECT_TRUE(slurp(d / "replay.csv") == recorded)
        << "the replay's samples differ from the recording: " << (d / "replay.csv");
}

// Where a late row is replayed decides the late_data rows: the edge sends its last seconds
// before a loss again as historical, older than the node's Bad mark, and live they came
// after it, in the gap the mark opened. Replayed at their own time they would land before
// the mark, which would close a gap of their own: two rows where the control room wrote one.
TEST(RecordedControlRoom, LateRowsOlderThanTheLossFillTheGapTheyArrivedIn) {
    const auto d = scratch() / "replay-late-order";
    std::filesystem::create_directories(d);
    write_text(d / "room.toml",
               "[project]\nname = \"room\"\n\n[[bus]]\nname = \"plant\"\nkind = "
               "\"sparkplug\"\nbroker = \"mqtt://127.0.0.1:1\"\ngroup = \"fleet\"\n"
               "nodes = [\"a\"]\ntime = \"data\"\n\n[[signal]]\nname = \"a.x\"\n");
    write_text(d / "room.csv",
               "time,signal,value,unit,quality,arrival\n"
               "1.000000,a.x,1,,good,\n"
               "2.000000,a.x,nan,,bad/no_communication,\n"  // the broker is lost
               "5.000000,a.x,5,,good,\n"                    // back, live
               "1.500000,a.x,1.5,,good,late\n"              // sent again: older than the loss
               "3.000000,a.x,3,,good,late\n"
               "4.000000,a.x,4,,good,late\n"
               "6.000000,a.x,nan,,bad/no_communication,\n");  // the NDEATH
    Process replay({kFovea, "replay", (d / "room.toml").string(), "--log",
                    (d / "room.csv").string(), "--headless", "--speed", "max", "--alarms",
                    (d / "alarms.csv").string(), "--samples", (d / "again.csv").string()},
                   d / "replay.out");
    ASSERT_EQ(replay.wait(), 0) << replay.output();
    EXPECT_EQ(rows_of_event(csv_rows(d / "alarms.csv"), "late_data"),
              std::vector<std::string>{"6.000000,,,,,3,,,late_data,node 'a': data from 1.500000 s "
                                       "to 4.000000 s arrived late (3 samples)"})
        << slurp(d / "alarms.csv");
    EXPECT_EQ(slurp(d / "again.csv"), slurp(d / "room.csv"));
}

}  // namespace
}  // namespace fovea::testing
