// fovea render PROJECT ...: the board (or another panel) at a data time, headless,
// through the same code the window paints with.

#include <QApplication>
#include <QImage>
#include <cstdlib>
#include <fstream>
#include <thread>

#include <fmt/format.h>

#include "layouts/layout_json.h"
#include "runtime/app/board/board_view.h"
#include "runtime/app/cli.h"
#include "runtime/app/gui/palette.h"
#include "runtime/duration.h"
#include "runtime/project.h"
#include "runtime/session.h"

namespace fovea::app {

namespace {

const CommandSpec kRender{
    "render",
    "fovea render PROJECT [--at 75s] [--panel board] [--size 1920x1080] [--dpr 1] --out board.png\n"
    "                     [--layout board.json]\n"
    "  Runs the project's simulated buses at full speed up to data time --at, then renders the\n"
    "  panel as the window would show it. --layout also writes every instrument's rectangle,\n"
    "  level, DOI and anchor as JSON.",
    {"at", "panel", "size", "dpr", "out", "layout", "log"},
    {}};

std::optional<QSize> parse_size(const std::string& text) {
    int w = 0, h = 0;
    char x = 0;
    if (std::sscanf(text.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X')) return std::nullopt;
    if (w < 64 || h < 64 || w > 16384 || h > 16384) return std::nullopt;
    return QSize(w, h);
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
        print_usage_error(kRender, cl->positional.empty() ? "no project given" : "give exactly one project");
        return kUsageError;
    }
    const auto out = cl->value("out");
    if (!out) {
        print_usage_error(kRender, "--out FILE.png is required");
        return kUsageError;
    }
    const std::string panel = cl->value("panel").value_or("board");
    if (panel != "board") {
        print_usage_error(kRender, fmt::format("--panel {} is not available in this build (board is)", panel));
        return kUsageError;
    }
    if (cl->value("log")) {
        print_usage_error(kRender, "--log is not available in this build yet; render a simulated project");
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
    runtime::SessionOptions options;
    options.sim_speed = 0.0;
    options.sim_duration_ns = at_ns;
    auto created = runtime::Session::create(*project, options);
    if (!created) {
        fmt::print(stderr, "{}", created.error().str());
        return kInputError;
    }
    runtime::Session& session = **created;
    if (at_ns > 0) {
        session.start();
        while (!session.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        session.stop();  // the engine processes everything delivered before it returns
    }

    // Widgets need an application; without a display, render offscreen.
    if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY") && !std::getenv("QT_QPA_PLATFORM"))
        setenv("QT_QPA_PLATFORM", "offscreen", 1);
    int qt_argc = 1;
    QApplication app(qt_argc, argv);
    app.setPalette(gui::control_room_palette());
    app.setFont(QFont("DejaVu Sans", 10));
    auto content = board::build_board_content(session.project(), session.registry());
    if (!content) {
        fmt::print(stderr, "{}", content.error().str());
        return kInputError;
    }
    board::BoardView view(session.project(), std::move(*content),
                          {&session.engine().model(), &session.alarms(), &session.doi()});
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
    return kOk;
}

}  // namespace fovea::app
