// fovea explore PROJECT --log LOG... --signals A,B --brush EXPR: the explore panel's
// brush, headless (issue #22 item 6). The logs are replayed as fast as possible, the
// signals resampled on a common grid (--rate), and every item's DOI written as
// time,doi (--items), or the focused intervals printed as from,to,doi_max (--intervals).
// With --window the same items open in the interactive panel (gui/explore_window.h).

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "adapters/replay/sample_log_format.h"
#include "instruments/explore/brush.h"
#include "instruments/explore/brush_eval.h"
#include "instruments/explore/intervals.h"
#include "runtime/app/cli.h"
#include "runtime/app/cli_values.h"
#include "runtime/app/commands.h"
#include "runtime/app/explore_items.h"
#include "runtime/app/gui/explore_window.h"
#include "runtime/app/gui/window_app.h"
#include "runtime/app/replay_setup.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

namespace {

namespace explore = instruments::explore;

struct ExploreOptions {
    std::string project;
    std::vector<std::string> logs, more_logs;
    double rate_hz = 10.0;
    std::vector<std::string> signals;
    std::string brush;
    std::string items;  // "-": standard output
    bool intervals = false;
    bool window = false;
};

// "10Hz", "2.5 Hz" or "10": grid times per second, in (0, 1 MHz].
CLI::Validator rate_hz() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            std::string number = text;
            for (const char* unit : {"Hz", "hz"})
                if (number.ends_with(unit)) number.resize(number.size() - 2);
            while (!number.empty() && number.back() == ' ') number.pop_back();
            double rate = 0.0;
            try {
                std::size_t used = 0;
                rate = std::stod(number, &used);
                if (used != number.size()) rate = 0.0;
            } catch (const std::exception&) {
                rate = 0.0;
            }
            if (!(rate > 0.0 && rate <= 1e6))
                return fmt::format("\"{}\" is not a rate (try 10Hz, 50Hz, 0.5Hz)", text);
            text = fmt::format("{}", rate);
            return {};
        },
        "");
}

// The brush: a [[brush]] of the project by name, or an expression.
std::string brush_text(const runtime::Project& project, const std::string& brush) {
    for (const auto& b : project.brushes)
        if (b.name == brush) return b.expr;
    return brush;
}

void write_csv(std::FILE* out, const explore::ItemTable& table, std::span<const float> doi) {
    fmt::memory_buffer line;
    std::fputs("time,doi\n", out);
    for (std::size_t i = 0; i < table.size(); ++i) {
        line.clear();
        adapters::replay::append_seconds(line, table.time(i));
        fmt::format_to(std::back_inserter(line), ",{}\n", doi[i]);
        std::fwrite(line.data(), 1, line.size(), out);
    }
}

void print_intervals(const std::vector<explore::FocusedInterval>& intervals) {
    fmt::memory_buffer line;
    std::fputs("from,to,doi_max\n", stdout);
    for (const auto& f : intervals) {
        line.clear();
        adapters::replay::append_seconds(line, f.from_ns);
        line.push_back(',');
        adapters::replay::append_seconds(line, f.to_ns);
        fmt::format_to(std::back_inserter(line), ",{}\n", f.doi_max);
        std::fwrite(line.data(), 1, line.size(), stdout);
    }
}

int write_items(const ExploreOptions& o, const explore::ItemTable& table,
                std::span<const float> doi) {
    if (o.items.empty() && o.intervals) return kOk;
    if (o.items.empty() || o.items == "-") {
        write_csv(stdout, table, doi);
        return kOk;
    }
    std::FILE* out = std::fopen(o.items.c_str(), "w");
    if (!out) {
        fmt::print(stderr, "fovea explore: cannot write {}: {}\n", o.items, std::strerror(errno));
        return kInputError;
    }
    write_csv(out, table, doi);
    const bool failed = std::ferror(out) != 0;
    if (std::fclose(out) != 0 || failed) {
        fmt::print(stderr, "fovea explore: cannot write {}: {}\n", o.items, std::strerror(errno));
        return kInputError;
    }
    return kOk;
}

// --window: the signals asked for and those the project's brushes name, so that every
// [[brush]] has its axes.
std::vector<std::string> window_signals(const runtime::Project& project,
                                        std::vector<std::string> signals) {
    for (const auto& b : project.brushes)
        if (const auto node = explore::parse_brush(b.expr))
            for (const std::string& s : explore::brush_signals(*node))
                if (std::find(signals.begin(), signals.end(), s) == signals.end())
                    signals.push_back(s);
    return signals;
}

int run_explore_window(const ExploreOptions& o, const ReplayLogs& logs, char** argv) {
    // The project as its file holds it: saving writes its [[brush]] tables back.
    auto project = runtime::load_project(o.project);
    if (!project) {
        fmt::print(stderr, "{}", project.error().str());
        return kInputError;
    }
    if (!o.brush.empty()) {
        const std::string expr = brush_text(*project, o.brush);
        if (const auto brush = explore::parse_brush(expr); !brush) {
            fmt::print(stderr, "{}\n  {}\n", brush.error().str(), expr);
            return kUsageError;
        }
        if (expr == o.brush) {  // an expression, not a [[brush]] of the project: listed too
            models::display::BrushConfig given;
            given.name = o.brush;
            given.expr = expr;
            project->brushes.push_back(std::move(given));
        }
    }
    auto opened = runtime::Session::open(o.project, {.sources_from_logs = true});
    if (!opened) {
        fmt::print(stderr, "{}", opened.error().str());
        return kInputError;
    }
    const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / o.rate_hz));
    auto items = replay_items(std::move(*opened), logs, window_signals(*project, o.signals),
                              std::max<std::int64_t>(1, period_ns));
    if (!items) {
        fmt::print(stderr, "fovea explore: {}\n", items.error());
        return kInputError;
    }
    fmt::print(stderr, "{}", items->summary);
    if (!gui::display_available()) {
        fmt::print(stderr,
                   "fovea explore: --window needs a display (DISPLAY or WAYLAND_DISPLAY)\n");
        return kUsageError;
    }
    return gui::run_explore_window(
        *project, std::make_shared<const explore::ItemTable>(std::move(items->table)), 1, argv);
}

int run_explore(const CLI::App& command, const ExploreOptions& o, char** argv) {
    std::vector<std::filesystem::path> logs(o.logs.begin(), o.logs.end());
    logs.insert(logs.end(), o.more_logs.begin(), o.more_logs.end());
    if (logs.empty()) return usage_error(command, "no log given (--log LOG)");
    if (!o.window && o.brush.empty()) return usage_error(command, "no brush given (--brush EXPR)");
    const auto sorted = sort_logs(logs);
    if (!sorted) return usage_error(command, sorted.error().message);
    if (o.window) return run_explore_window(o, *sorted, argv);
    auto opened = runtime::Session::open(o.project, {.sources_from_logs = true});
    if (!opened) {
        fmt::print(stderr, "{}", opened.error().str());
        return kInputError;
    }
    const std::string expr = brush_text((*opened)->project(), o.brush);
    const auto brush = explore::parse_brush(expr);
    if (!brush) {
        fmt::print(stderr, "{}\n  {}\n", brush.error().str(), expr);
        return kUsageError;
    }
    const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / o.rate_hz));
    auto items =
        replay_items(std::move(*opened), *sorted, o.signals, std::max<std::int64_t>(1, period_ns));
    if (!items) {
        fmt::print(stderr, "fovea explore: {}\n", items.error());
        return kInputError;
    }
    fmt::print(stderr, "{}", items->summary);
    const explore::ItemTable& table = items->table;
    const auto bound = explore::BoundBrush::bind(*brush, table);
    if (!bound) {
        fmt::print(stderr, "{}\n  {}\n", bound.error().str(), expr);
        return kUsageError;
    }
    const std::vector<float> doi = bound->evaluate(table);
    const auto intervals = explore::focused_intervals(table, doi);
    fmt::print(stderr, "fovea explore: {} items of {} signals at {} Hz, {} focused intervals\n",
               table.size(), table.column_count(), o.rate_hz, intervals.size());
    if (o.intervals) print_intervals(intervals);
    if (const int written = write_items(o, table, doi); written != kOk) return written;
    return items->clean ? kOk : kInputError;
}

}  // namespace

Command declare_explore(CLI::App& fovea, char** argv) {
    auto* command = fovea.add_subcommand(
        "explore", "brush a log's signals as the explore panel does, headless (DOI per time)");
    auto o = std::make_shared<ExploreOptions>();
    command->add_option("PROJECT", o->project, "the project file (.toml)")->required();
    command->add_option("LOG", o->more_logs, "more logs, as with --log");
    repeatable(command->add_option("--log", o->logs,
                                   "a CAN log (candump or Vector ASC) or a sample log (.csv), as "
                                   "fovea replay reads; give --log several times for more"))
        ->type_name("LOG");
    repeatable(
        command->add_option("--signals", o->signals, "the axes: signal names, comma-separated"))
        ->required()
        ->delimiter(',')
        ->type_name("A,B");
    command
        ->add_option("--brush", o->brush,
                     "a brush expression, or the name of one of the project's [[brush]]: "
                     "range(S, LO, HI), range(S, LO, HI, FALLOFF), angle(A, B, DEG_LO, DEG_HI), "
                     "and(X, Y), or(X, Y), not(X) (required unless --window)")
        ->type_name("EXPR");
    command->add_option("--rate", o->rate_hz, "grid times per second (default 10Hz)")
        ->type_name("RATE")
        ->transform(rate_hz());
    command
        ->add_option("--items", o->items,
                     "write every item's time and DOI as time,doi (default: to standard "
                     "output unless --intervals is given; '-': standard output)")
        ->type_name("items.csv");
    command->add_flag("--intervals", o->intervals,
                      "print the focused intervals (runs of items with DOI > 0) as "
                      "from,to,doi_max");
    command->add_flag("--window", o->window,
                      "open the explore panel in a window: draw brushes with the mouse, "
                      "File > Save brushes writes them to the project's [[brush]] tables");
    command->footer(
        "An item is a grid time (a multiple of 1/RATE) at which every signal has had a "
        "sample; its values are each signal's last sample at or before it. DOI is in [0, 1]: "
        "range() is 1 inside [LO, HI] (smooth: falling linearly to 0 at LO - FALLOFF and HI + "
        "FALLOFF); angle() is 1 when the line from A to B, both normalised to [0, 1] by their "
        "range over the items and one unit apart, rises by DEG_LO to DEG_HI degrees; and, or, "
        "not are Lukasiewicz: max(0, x + y - 1), min(1, x + y), 1 - x. Times are data seconds.\n\n"
        "examples: fovea explore PROJECT drive.log --signals coolant,rpm --brush 'hot and "
        "slow' --intervals\n"
        "          fovea explore PROJECT --log drive.log --rate 50Hz --signals a,b --brush "
        "'angle(a, b, 10, 45)' --items items.csv\n"
        "          fovea explore PROJECT drive.log --signals coolant,rpm,speed --window\n\n"
        "In the window: drag along an axis for a range brush (Alt: smooth), across the gap "
        "between two axes for an angular brush; Shift ors the new brush with the current one, "
        "Ctrl ands them; drag an axis' name to move it, double-click it to flip, the wheel "
        "zooms an axis (Shift+wheel pans); right-click for more. Ctrl+Shift+Left/Right jump "
        "between the current brush's focused intervals.\n\n" +
        std::string(kExitCodes));
    return {command, [command, o, argv] { return run_explore(*command, *o, argv); }};
}

}  // namespace fovea::runtime::app
