// fovea render PROJECT ...: the board (or another panel) at a data time, headless,
// through the same code the window paints with.

#include <QApplication>
#include <QImage>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "instruments/sdof/settings.h"
#include "instruments/sdof/signal_overview.h"
#include "instruments/volume/png.h"
#include "instruments/volume/renderer.h"
#include "layouts/layout_json.h"
#include "runtime/app/board/board_view.h"
#include "runtime/app/cli.h"
#include "runtime/app/cli_values.h"
#include "runtime/app/commands.h"
#include "runtime/app/dbc_options.h"
#include "runtime/app/gui/window_app.h"
#include "runtime/app/headless_run.h"
#include "runtime/app/render_explore.h"
#include "runtime/app/replay_setup.h"
#include "runtime/app/volume_project.h"
#include "runtime/session.h"
#include "runtime/view_boards.h"

namespace fovea::runtime::app {

namespace {

struct RenderOptions {
    std::string project;
    DbcOptions dbc;  // instead of the project: one made in memory (dbc_options.h)
    std::vector<std::string> logs;
    std::vector<std::string> buses;  // --bus LOGBUS=PROJECTBUS
    std::int64_t at_ns = 0;          // 0: at once (without logs), at their end (with logs)
    std::string panel = "board";
    std::string view;  // --view: a [[view]] of the project; empty: the first
    PixelSize size{1920, 1080};
    double dpr = 1.0;
    std::int64_t timeout_ns = 0;
    std::string out, layout;
};

// The session to render, run up to --at: the project's own sources, or a replay.
struct RenderedSession {
    std::unique_ptr<runtime::Session> owned;
    std::optional<Replay> replay;
    bool log_clean = true;  // every log line read cleanly
    runtime::Session& session() { return replay ? *replay->session : *owned; }
};

// Simulated buses at full speed up to data time --at; a live project for --at of wall
// time, with what it delivered by then (issue #26). Nullopt when it failed (and said why).
std::optional<RenderedSession> run_project(const RenderOptions& o) {
    auto opened =
        open_session(o.project, o.dbc, {}, {.sim_speed = 0.0, .sim_duration_ns = o.at_ns});
    if (!opened) {
        fmt::print(stderr, "{}", opened.error().str());
        return std::nullopt;
    }
    RenderedSession rendered{.owned = std::move(*opened)};
    runtime::Session& session = *rendered.owned;
    if (o.at_ns == 0) return rendered;
    const RunOutcome outcome =
        run_session(session, {.wall_ns = session.live() ? o.at_ns : 0, .timeout_ns = o.timeout_ns});
    if (outcome.end == RunEnd::TimedOut) {
        print_timed_out("fovea render", outcome, o.timeout_ns);
        return std::nullopt;
    }
    print_silent_sources("fovea render", outcome);
    return rendered;
}

// The logs at full speed up to --at after their start, where the pacer holds them.
std::optional<RenderedSession> run_replay(const RenderOptions& o, const ReplayLogs& logs) {
    const std::vector<std::filesystem::path> paths(o.logs.begin(), o.logs.end());
    auto opened = open_session(o.project, o.dbc, paths, {.sources_from_logs = true});
    if (!opened) {
        fmt::print(stderr, "{}", opened.error().str());
        return std::nullopt;
    }
    auto pacer =
        std::make_shared<adapters::replay::ReplayPacer>(adapters::replay::ReplayPacer::kFullSpeed);
    if (o.at_ns > 0) pacer->pause_at_offset(o.at_ns);
    auto made = make_replay(std::move(*opened), logs, pacer);
    if (!made) {
        fmt::print(stderr, "{}", made.error().str());
        return std::nullopt;
    }
    RenderedSession rendered{.replay = std::move(*made)};
    Replay& replay = *rendered.replay;
    fmt::print(stderr, "{}", replay.warnings.str());
    runtime::Session& session = *replay.session;
    pacer->on_pause([&session] { session.wake(); });
    const RunOutcome outcome = run_session(
        session, {.timeout_ns = o.timeout_ns, .reached = [&pacer] { return pacer->paused(); }});
    const std::string summary =
        replay_summary(replay, rendered.log_clean);  // the logs' located errors first
    if (!rendered.log_clean || !pacer->start()) fmt::print(stderr, "{}", summary);
    if (outcome.end == RunEnd::TimedOut) {
        print_timed_out("fovea render", outcome, o.timeout_ns);
        return std::nullopt;
    }
    if (!pacer->start()) {
        fmt::print(stderr, "fovea render: the logs hold no frame to render\n");
        return std::nullopt;
    }
    if (o.at_ns > 0 && !pacer->paused())
        fmt::print(stderr, "fovea render: the logs end before --at; rendering their end\n");
    return rendered;
}

// The project's [volume] as its dock shows it at this data time: each linked object in
// its focus or context style by its signals' DOI, transitions settled.
int render_volume_panel(runtime::Session& session, const RenderOptions& o, bool log_clean) {
    const auto& config = session.project().volume;
    if (!config) {
        fmt::print(stderr, "{}: error: --panel volume: the project has no [volume] section\n",
                   session.project().file.string());
        return kInputError;
    }
    auto setup = setup_volume(*config, 2);
    if (!setup) {
        fmt::print(stderr, "{}\n", setup.error().str());
        return kInputError;
    }
    instruments::volume::FocusContext& styles = *setup->focus_context;
    if (const auto doi = session.doi().snapshot())
        styles.set_signal_doi([&](std::string_view name) -> std::optional<float> {
            const auto id = session.registry().find(std::string(name));
            if (!id || *id >= doi->signals.size()) return std::nullopt;
            return doi->signals[*id];
        });
    styles.step(0);
    styles.step(10'000'000'000);
    instruments::volume::Scene scene;
    scene.looks = styles.looks();
    scene.global = setup->global;
    instruments::volume::Image image;
    instruments::volume::render(*setup->volume, scene, o.size.width, o.size.height, image,
                                {.threads = 2});
    if (const auto written =
            instruments::volume::write_png(o.out, image.width, image.height, image.rgba);
        !written) {
        fmt::print(stderr, "fovea render: {}\n", written.error().str());
        return kInputError;
    }
    fmt::print(stderr, "fovea render: {} at {:.3f} s, the volume of {} objects\n", o.out,
               static_cast<double>(session.engine().data_time()) * 1e-9,
               setup->volume->objects().size());
    return log_clean ? kOk : kInputError;
}

// The signal overview at this data time, every tile at its settled blur.
int render_overview_panel(runtime::Session& session, const RenderOptions& o, bool log_clean) {
    const auto doi = session.doi().snapshot();
    const std::span<const float> relevance =
        doi ? std::span<const float>(doi->signals) : std::span<const float>();
    QImage image = instruments::sdof::render_overview(
        session.engine().model(), relevance, session.engine().data_time(),
        QSize(o.size.width, o.size.height) * o.dpr, session.project().sdof);
    image.setDevicePixelRatio(o.dpr);
    if (!image.save(QString::fromStdString(o.out), "PNG")) {
        fmt::print(stderr, "fovea render: cannot write '{}'\n", o.out);
        return kInputError;
    }
    fmt::print(stderr, "fovea render: {} at {:.3f} s, the overview of {} signals\n", o.out,
               static_cast<double>(session.engine().data_time()) * 1e-9, session.registry().size());
    return log_clean ? kOk : kInputError;
}

int render_board(runtime::Session& session, const RenderOptions& o, bool log_clean) {
    const runtime::Project& project = session.project();
    std::size_t shown = 0;
    if (!o.view.empty()) {
        const auto found = runtime::find_view(project, o.view);
        if (!found) {
            std::string names;
            for (const auto& v : project.views) names += (names.empty() ? "" : ", ") + v.name;
            fmt::print(stderr, "{}: error: --view {}: the project has {}\n", project.file.string(),
                       o.view, names.empty() ? std::string("no [[view]]") : "the views " + names);
            return kInputError;
        }
        shown = *found;
    }
    auto content = board::build_board_content(project, runtime::view_boards(project)[shown],
                                              session.registry());
    if (!content) {
        fmt::print(stderr, "{}", content.error().str());
        return kInputError;
    }
    board::BoardView view(session, std::move(*content));
    const QImage image =
        view.render_still(QSize(o.size.width, o.size.height), o.dpr, session.engine().data_time());
    if (!image.save(QString::fromStdString(o.out), "PNG")) {
        fmt::print(stderr, "fovea render: cannot write '{}'\n", o.out);
        return kInputError;
    }
    if (!o.layout.empty()) {
        std::ofstream json(o.layout, std::ios::binary);
        json << layouts::layout_json(view.frame(), view.layout_groups()) << '\n';
        if (!json) {
            fmt::print(stderr, "fovea render: cannot write '{}'\n", o.layout);
            return kInputError;
        }
    }
    const auto& frame = view.frame();
    const std::string& view_name = view.content().view;
    fmt::print(stderr, "fovea render: {} at {:.3f} s, {}{} instruments{}\n", o.out,
               static_cast<double>(session.engine().data_time()) * 1e-9,
               view_name.empty() ? "" : fmt::format("view '{}', ", view_name),
               frame.instruments.size(),
               frame.fits ? "" : " (they do not all fit: lower levels shown)");
    return log_clean ? kOk : kInputError;
}

int render(const CLI::App& command, const RenderOptions& o, char** argv) {
    const auto sorted =
        sort_logs(std::vector<std::filesystem::path>(o.logs.begin(), o.logs.end()), o.buses);
    if (!sorted) return usage_error(command, sorted.error().message);
    if (const std::string wrong = project_or_dbc(
            o.project, o.dbc, std::vector<std::filesystem::path>(o.logs.begin(), o.logs.end()));
        !wrong.empty())
        return usage_error(command, wrong);
    auto rendered = o.logs.empty() ? run_project(o) : run_replay(o, *sorted);
    if (!rendered) return kInputError;
    runtime::Session& session = rendered->session();

    // Widgets need an application; without a display, render offscreen.
    if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY") &&
        !std::getenv("QT_QPA_PLATFORM"))
        setenv("QT_QPA_PLATFORM", "offscreen", 1);
    int qt_argc = 1;
    const auto app = gui::make_application(qt_argc, argv);
    if (o.panel == "volume") return render_volume_panel(session, o, rendered->log_clean);
    if (o.panel == "sdof") return render_overview_panel(session, o, rendered->log_clean);
    if (o.panel == "explore") {
        if (o.logs.empty()) return usage_error(command, "--panel explore needs --log LOG");
        const int code = render_explore_panel(
            {o.project, session.engine().data_time(), o.size, o.dpr, o.out}, *sorted);
        return code == kOk && !rendered->log_clean ? kInputError : code;
    }
    return render_board(session, o, rendered->log_clean);
}

}  // namespace

Command declare_render(CLI::App& fovea, char** argv) {
    auto* command = fovea.add_subcommand("render", "render the board at a data time, headless");
    auto o = std::make_shared<RenderOptions>();
    command->add_option("PROJECT", o->project,
                        "the project file (.toml), unless --dbc or the logs are sample logs");
    declare_dbc_options(*command, o->dbc, false);
    command->add_option("--out", o->out, "the PNG to write")->type_name("board.png")->required();
    command
        ->add_option("--at", o->at_ns,
                     "the data time to render: of the simulated buses (run at full speed), "
                     "after the logs' start, or, on a live project, wall time from the start")
        ->type_name("DURATION")
        ->transform(duration_ns("75s", true));
    repeatable(
        command->add_option("--log", o->logs,
                            "replay these logs, as `fovea replay` would, instead of running the "
                            "project's buses (to their end without --at)"))
        ->type_name("LOG");
    repeatable(command->add_option("--bus", o->buses,
                                   "with --log: the logs' bus LOGBUS is the project's bus "
                                   "PROJECTBUS, as in `fovea replay`"))
        ->type_name("LOGBUS=PROJECTBUS");
    command
        ->add_option("--panel", o->panel,
                     "board, sdof (the signal overview), volume, or explore (parallel "
                     "coordinates of the signals the project's [[brush]] name, brushed; needs "
                     "--log)")
        ->type_name("board|sdof|volume|explore")
        ->capture_default_str()
        ->check(one_of({"board", "sdof", "volume", "explore"},
                       "{}: choose board, sdof (the signal overview), volume or explore"));
    command
        ->add_option("--view", o->view,
                     "the [[view]] of the project to render (--panel board; default: the "
                     "first view)")
        ->type_name("NAME");
    command->add_option("--size", o->size, "the image, in device-independent pixels")
        ->type_name("WxH")
        ->default_str("1920x1080")
        ->check(pixel_size(64, 16384, "each 64..16384"));
    command->add_option("--dpr", o->dpr, "device pixel ratio")
        ->type_name("X")
        ->capture_default_str()
        ->check(real_number(1, 4, false, "must be between 1 and 4"));
    command
        ->add_option("--timeout", o->timeout_ns,
                     "give up when the render is not done after this much wall time: exit "
                     "code 1, naming the sources still waiting")
        ->type_name("DURATION")
        ->transform(duration_ns("30s, 2min", false));
    command
        ->add_option("--layout", o->layout,
                     "also write every instrument's rectangle, level, DOI and anchor as JSON")
        ->type_name("board.json");
    command->footer(
        "Renders the panel as the window would show it. A live project (SocketCAN buses, Modbus "
        "devices) never reaches a data time by itself: --at T there means T of wall time from "
        "the start, after which the board is rendered with what arrived, and each source that "
        "delivered nothing is named on standard error. Without --at the project is rendered at "
        "once.\n\n"
        "examples: fovea render PROJECT --at 75s --size 1920x1080 --out board.png --layout "
        "board.json\n"
        "          fovea render PROJECT --log drive.log --at 75s --panel sdof --out overview.png\n"
        "          fovea render PROJECT --log drive.log --at 75s --panel explore --out "
        "explore.png\n"
        "          fovea render PLANT.toml --at 10s --timeout 30s --out plant.png\n"
        "          fovea render VIEWS.toml --view plant --at 5s --out plant.png\n"
        "          fovea render --dbc car.dbc --log drive.log --out board.png\n"
        "          fovea render --log samples.csv --out board.png\n\n"
        "With --dbc instead of a PROJECT the board is the project `fovea new` would write for "
        "the DBCs and logs, made in memory; sample logs (.csv) need no PROJECT (a board of "
        "their signals, one group per name prefix). A PROJECT without [[group]] renders on its "
        "generated board.\n\n" +
        std::string(kExitCodes));
    return {command, [command, o, argv] { return render(*command, *o, argv); }};
}

}  // namespace fovea::runtime::app
