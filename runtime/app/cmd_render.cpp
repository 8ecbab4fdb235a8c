// fovea render PROJECT ...: the board (or another panel) at a data time, headless,
// through the same code the window paints with.

#include <QApplication>
#include <QImage>
#include <cstdlib>
#include <fstream>
#include <thread>

#include <fmt/format.h>

#include "instruments/sdof/settings.h"
#include "instruments/sdof/signal_overview.h"
#include "instruments/volume/png.h"
#include "instruments/volume/renderer.h"
#include "layouts/layout_json.h"
#include "runtime/app/board/board_view.h"
#include "runtime/app/cli.h"
#include "runtime/app/gui/window_app.h"
#include "runtime/app/replay_setup.h"
#include "runtime/app/volume_project.h"
#include "runtime/duration.h"
#include "runtime/project.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

namespace {

const CommandSpec kRender{
    "render",
    "fovea render PROJECT [--log LOG...] [--at 75s] [--panel board|sdof|volume] [--size 1920x1080] "
    "[--dpr "
    "1]\n"
    "                     --out board.png [--layout board.json]\n"
    "  Runs the project's simulated buses at full speed up to data time --at (or replays the\n"
    "  logs, as `fovea replay` would, up to --at after their start; to their end without --at),\n"
    "  then renders the panel as the window would show it. --layout also writes every\n"
    "  instrument's rectangle, level, DOI and anchor as JSON.",
    {"at", "panel", "size", "dpr", "out", "layout", "log"},
    {}};

std::optional<QSize> parse_size(const std::string& text) {
    int w = 0, h = 0;
    char x = 0;
    if (std::sscanf(text.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X'))
        return std::nullopt;
    if (w < 64 || h < 64 || w > 16384 || h > 16384) return std::nullopt;
    return QSize(w, h);
}

// The project's [volume] as its dock shows it at this data time: each linked object in
// its focus or context style by its signals' DOI, transitions settled.
int render_volume_panel(runtime::Session& session, QSize size, const std::string& out,
                        bool log_clean) {
    const auto& config = session.project().volume;
    if (!config) {
        fmt::print(stderr, "{}: error: --panel volume: the project has no [volume] section\n",
                   session.project().file.string());
        return kInputError;
    }
    auto setup = setup_volume(*config, 2);
    if (!setup) {
        fmt::print(stderr, "{}\n", setup.error());
        return kInputError;
    }
    instruments::volume::FocusContext& styles = *setup->focus_context;
    if (const auto doi = session.doi().snapshot())
        for (std::size_t o = 0; o < styles.size(); ++o)
            for (const std::string& name : styles.signals(static_cast<int>(o)))
                if (auto id = session.registry().find(name); id && *id < doi->signals.size())
                    styles.set_doi(static_cast<int>(o),
                                   std::max(styles.doi(static_cast<int>(o)), doi->signals[*id]));
    styles.step(0);
    styles.step(10'000'000'000);
    instruments::volume::Scene scene;
    scene.looks = styles.looks();
    scene.global = setup->global;
    instruments::volume::Image image;
    instruments::volume::render(*setup->volume, scene, size.width(), size.height(), image,
                                {.threads = 2});
    std::string error;
    if (!instruments::volume::write_png(out, image.width, image.height, image.rgba, error)) {
        fmt::print(stderr, "fovea render: {}\n", error);
        return kInputError;
    }
    fmt::print(stderr, "fovea render: {} at {:.3f} s, the volume of {} objects\n", out,
               static_cast<double>(session.engine().data_time()) * 1e-9,
               setup->volume->objects().size());
    return log_clean ? kOk : kInputError;
}

}  // namespace

int cmd_render(std::span<char* const> args, char** argv) {
    const auto cl = parse_command_line(args, kRender);
    if (!cl) return kUsageError;
    if (cl->has("help")) {
        fmt::print("usage: {}\n", kRender.usage);
        return kOk;
    }
    if (cl->positional.size() != 1) {
        print_usage_error(kRender,
                          cl->positional.empty() ? "no project given" : "give exactly one project");
        return kUsageError;
    }
    const auto out = cl->value("out");
    if (!out) {
        print_usage_error(kRender, "--out FILE.png is required");
        return kUsageError;
    }
    const std::string panel = cl->value("panel").value_or("board");
    if (panel != "board" && panel != "sdof" && panel != "volume") {
        print_usage_error(
            kRender,
            fmt::format("--panel {}: choose board, sdof (the signal overview) or volume", panel));
        return kUsageError;
    }
    std::vector<std::filesystem::path> logs;
    for (const auto& l : cl->values("log")) logs.emplace_back(l);
    const auto sorted = sort_logs(logs);
    if (!sorted) {
        print_usage_error(kRender, sorted.error());
        return kUsageError;
    }
    const auto size = parse_size(cl->value("size").value_or("1920x1080"));
    if (!size) {
        print_usage_error(kRender, "--size must be WIDTHxHEIGHT, each 64..16384");
        return kUsageError;
    }
    const double dpr = std::strtod(cl->value("dpr").value_or("1").c_str(), nullptr);
    if (!(dpr >= 1.0 && dpr <= 4.0)) {
        print_usage_error(kRender, "--dpr must be between 1 and 4");
        return kUsageError;
    }
    std::int64_t at_ns = 0;
    if (auto at = cl->value("at")) {
        const auto ns = runtime::parse_duration(*at);
        if (!ns) {
            print_usage_error(kRender, fmt::format("--at \"{}\" is not a duration (try 75s)", *at));
            return kUsageError;
        }
        at_ns = *ns;
    }

    auto project = runtime::load_project(cl->positional[0]);
    if (!project) {
        fmt::print(stderr, "{}", project.error().str());
        return kInputError;
    }
    std::unique_ptr<runtime::Session> owned;
    std::optional<Replay> replay;
    bool log_clean = true;
    if (logs.empty()) {
        runtime::SessionOptions options;
        options.sim_speed = 0.0;
        options.sim_duration_ns = at_ns;
        auto created = runtime::Session::create(*project, options);
        if (!created) {
            fmt::print(stderr, "{}", created.error().str());
            return kInputError;
        }
        owned = std::move(*created);
        if (at_ns > 0) {
            owned->start();
            while (!owned->finished()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
            owned->stop();  // the engine processes everything delivered before it returns
        }
    } else {
        // The logs at full speed up to --at after their start, where the pacer holds them.
        auto pacer = std::make_shared<adapters::replay::ReplayPacer>(
            adapters::replay::ReplayPacer::kFullSpeed);
        if (at_ns > 0) pacer->pause_at_offset(at_ns);
        auto made = make_replay(*project, *sorted, pacer);
        if (!made) {
            fmt::print(stderr, "{}", made.error().str());
            return kInputError;
        }
        replay = std::move(*made);
        fmt::print(stderr, "{}", replay->warnings.str());
        replay->session->start();
        while (!replay->session->finished() && !pacer->paused())
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        replay->session->stop();
        const std::string summary =
            replay_summary(*replay, log_clean);  // the logs' located errors first
        if (!log_clean || !pacer->start()) fmt::print(stderr, "{}", summary);
        if (!pacer->start()) {
            fmt::print(stderr, "fovea render: the logs hold no frame to render\n");
            return kInputError;
        }
        if (at_ns > 0 && !pacer->paused())
            fmt::print(stderr, "fovea render: the logs end before --at; rendering their end\n");
    }
    runtime::Session& session = replay ? *replay->session : *owned;

    // Widgets need an application; without a display, render offscreen.
    if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY") &&
        !std::getenv("QT_QPA_PLATFORM"))
        setenv("QT_QPA_PLATFORM", "offscreen", 1);
    int qt_argc = 1;
    const auto app = gui::make_application(qt_argc, argv);
    if (panel == "volume") return render_volume_panel(session, *size, *out, log_clean);
    if (panel == "sdof") {
        // The signal overview at this data time, every tile at its settled blur.
        const auto doi = session.doi().snapshot();
        const std::span<const float> relevance =
            doi ? std::span<const float>(doi->signals) : std::span<const float>();
        QImage image = instruments::sdof::render_overview(
            session.engine().model(), relevance, session.engine().data_time(), *size * dpr,
            instruments::sdof::settings_from_project(session.project().sdof));
        image.setDevicePixelRatio(dpr);
        if (!image.save(QString::fromStdString(*out), "PNG")) {
            fmt::print(stderr, "fovea render: cannot write '{}'\n", *out);
            return kInputError;
        }
        fmt::print(stderr, "fovea render: {} at {:.3f} s, the overview of {} signals\n", *out,
                   static_cast<double>(session.engine().data_time()) * 1e-9,
                   session.registry().size());
        return log_clean ? kOk : kInputError;
    }
    auto content = board::build_board_content(session.project(), session.registry());
    if (!content) {
        fmt::print(stderr, "{}", content.error().str());
        return kInputError;
    }
    board::BoardView view(session, std::move(*content));
    const QImage image = view.render_still(*size, dpr, session.engine().data_time());
    if (!image.save(QString::fromStdString(*out), "PNG")) {
        fmt::print(stderr, "fovea render: cannot write '{}'\n", *out);
        return kInputError;
    }
    if (auto layout = cl->value("layout")) {
        std::ofstream json(*layout, std::ios::binary);
        json << layouts::layout_json(view.frame(), view.layout_groups()) << '\n';
        if (!json) {
            fmt::print(stderr, "fovea render: cannot write '{}'\n", *layout);
            return kInputError;
        }
    }
    const auto& frame = view.frame();
    fmt::print(stderr, "fovea render: {} at {:.3f} s, {} instruments{}\n", *out,
               static_cast<double>(session.engine().data_time()) * 1e-9, frame.instruments.size(),
               frame.fits ? "" : " (they do not all fit: lower levels shown)");
    return log_clean ? kOk : kInputError;
}

}  // namespace fovea::runtime::app
