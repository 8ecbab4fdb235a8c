// `fovea replay --report` (issue #21 item 5): the collector's bookkeeping on hand-made
// samples, and the report of a real replay loaded in Debian's headless Chromium, which
// must find every section, one timeline bar per activation in the journal the same
// replay wrote, one quality row per signal, and nothing fetched from anywhere.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "runtime/report/report_collector.h"
#include "tests/support/command.h"
#include "tests/support/files.h"

namespace {

namespace fs = std::filesystem;
using fovea::models::Quality;
using fovea::models::QualityReason;
using fovea::models::Sample;
using fovea::runtime::report::ReportCollector;

constexpr std::int64_t kS = 1'000'000'000;

TEST(ReportCollector, TimeInEachQualityAndStaleness) {
    fovea::models::SignalRegistry registry;
    ASSERT_TRUE(registry.add({.name = "a"}));
    ASSERT_TRUE(registry.add({.name = "never"}));
    ReportCollector c(registry, {});
    const Sample s[] = {{0, 1.0, 0, Quality::good()},
                        {4 * kS, 2.0, 0, Quality::uncertain(QualityReason::LastUsable)},
                        {5 * kS, 3.0, 0, Quality::bad(QualityReason::NoCommunication)},
                        {6 * kS, 4.0, 0, Quality::good()}};
    c.on_samples(s);
    c.on_staleness(0, 8 * kS, true);  // due at 8 s, silent until the end at 10 s
    c.on_time(10 * kS);
    const auto d = c.data();
    EXPECT_EQ(d.signals[0].samples, 4u);
    EXPECT_EQ(d.signals[0].good_ns, 4 * kS + 4 * kS);  // 0-4 s, 6-10 s (stale from 8 s)
    EXPECT_EQ(d.signals[0].uncertain_ns, 1 * kS);
    EXPECT_EQ(d.signals[0].bad_ns, 1 * kS);
    EXPECT_EQ(d.signals[0].stale_ns, 2 * kS);
    EXPECT_EQ(d.signals[1].first_ns, -1);
    EXPECT_EQ(d.first_ns, 0);
    EXPECT_EQ(d.end_ns, 10 * kS);
}

TEST(ReportCollector, TracesOfWatchedSignalsOnlyAndBounded) {
    fovea::models::SignalRegistry registry;
    ASSERT_TRUE(registry.add({.name = "watched"}));
    ASSERT_TRUE(registry.add({.name = "other"}));
    fovea::runtime::alarms::Rule rule;
    rule.signal_ids = {0};
    ReportCollector c(registry, {rule});
    std::vector<Sample> batch;
    const std::size_t n = fovea::runtime::report::kMaxTracePoints * 3;
    for (std::size_t i = 0; i < n; ++i) {
        batch.push_back({static_cast<std::int64_t>(i), 1.0, 0, Quality::good()});
        batch.push_back({static_cast<std::int64_t>(i), 1.0, 1, Quality::good()});
    }
    c.on_samples(batch);
    const auto d = c.data();
    EXPECT_TRUE(d.traces[1].t_ns.empty());
    EXPECT_LT(d.traces[0].t_ns.size(), fovea::runtime::report::kMaxTracePoints);
    EXPECT_GT(d.traces[0].t_ns.size(), fovea::runtime::report::kMaxTracePoints / 4);
    EXPECT_TRUE(std::is_sorted(d.traces[0].t_ns.begin(), d.traces[0].t_ns.end()));
    EXPECT_EQ(d.traces[0].t_ns.front(), 0);
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
        ++n;
    return n;
}

// The part of `dom` inside <section id="ID">.
std::string section(const std::string& dom, const std::string& id) {
    const auto begin = dom.find("<section id=\"" + id + "\"");
    if (begin == std::string::npos) return {};
    return dom.substr(begin, dom.find("</section>", begin) - begin);
}

TEST(ReplayReport, ChromiumLoadsItAndFindsWhatTheReplayDid) {
    const fovea::testing::TempDir dir("report");
    const std::string bin = FOVEA_BIN,
                      demo = std::string(FOVEA_SOURCE_DIR) + "/models/demo/demo.toml";
    const fs::path log = dir / "demo.log", report = dir / "report.html", journal = dir / "j.csv";
    ASSERT_EQ(fovea::testing::run_command(bin + " sim --out " + log.string()).exit_code, 0);
    const auto replay = fovea::testing::run_command(
        bin + " replay " + demo + " --log " + log.string() + " --speed max --alarms " +
        journal.string() + " --report " + report.string());
    ASSERT_EQ(replay.exit_code, 0) << replay.output;
    const std::string html = slurp(report);
    // Self-contained: no script, nothing to fetch.
    EXPECT_EQ(html.find("<script"), std::string::npos);
    EXPECT_EQ(html.find("src="), std::string::npos);
    EXPECT_EQ(html.find("href="), std::string::npos);

    const auto chromium = fovea::testing::run_command(
        "chromium --headless --no-sandbox --disable-gpu --dump-dom file://" + report.string(),
        fovea::testing::Stderr::Dropped);
    ASSERT_EQ(chromium.exit_code, 0);
    const std::string& dom = chromium.output;
    for (const char* id : {"summary", "timeline", "kpis", "frequent", "chattering", "standing",
                           "traces", "quality", "source"})
        EXPECT_FALSE(section(dom, id).empty()) << "no section " << id;

    const std::string rows = slurp(journal);
    const std::size_t activations = count(rows, ",activate,");
    ASSERT_GT(activations, 0u);
    EXPECT_EQ(count(section(dom, "timeline"), "<rect"), activations);
    EXPECT_EQ(count(section(dom, "traces"), "<polyline"), activations);
    // The summary line's annunciations, in the KPI table.
    std::smatch m;
    ASSERT_TRUE(std::regex_search(replay.output, m, std::regex("(\\d+) annunciated")));
    EXPECT_NE(section(dom, "kpis").find("<td class=\"n\">" + m[1].str() + "</td>"),
              std::string::npos);
    // One row per signal of the project, after the header row.
    const auto check = fovea::testing::run_command(bin + " check " + demo);
    ASSERT_TRUE(std::regex_search(check.output, m, std::regex("ok \\((\\d+) signals")));
    EXPECT_EQ(count(section(dom, "quality"), "<tr>"), 1 + std::stoul(m[1].str()));
    // The frames the replay says it read.
    ASSERT_TRUE(std::regex_search(replay.output, m, std::regex("replayed (\\d+) frames")));
    EXPECT_NE(section(dom, "source").find("<td class=\"n\">" + m[1].str() + "</td>"),
              std::string::npos);
}

TEST(ReplayReport, AnUnwritablePathFailsBeforeTheReplay) {
    const std::string bin = FOVEA_BIN,
                      demo = std::string(FOVEA_SOURCE_DIR) + "/models/demo/demo.toml";
    const auto r = fovea::testing::run_command(bin + " replay " + demo +
                                               " --log /dev/null --report /no/such/dir/r.html");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot write '/no/such/dir/r.html'"), std::string::npos) << r.output;
}

}  // namespace
