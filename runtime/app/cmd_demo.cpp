// `fovea` without a command: the bundled demo project in the window, or printed on the
// console while it runs when there is no display.

#include <cstdio>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "runtime/app/cli.h"
#include "runtime/app/commands.h"
#include "runtime/app/gui/window_app.h"
#include "runtime/app/headless_run.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

namespace {

// One line a second: the data time, a few values, and every signal that is not good.
void print_board(runtime::Session& session) {
    const auto& model = session.engine().model();
    const auto& registry = session.registry();
    auto value = [&](std::string_view name) {
        const auto id = registry.find(name);
        const auto s = id ? model.latest(*id) : std::nullopt;
        return s ? s->value : 0.0;
    };
    std::string not_good;
    for (models::SignalId id = 0; id < registry.size(); ++id) {
        const auto q = model.current_quality(id);
        if (!q.is_good() && model.latest(id))
            not_good += fmt::format(" {}={}", registry.info(id).name, models::format_quality(q));
    }
    const double t = static_cast<double>(session.engine().stats().data_time_ns) * 1e-9;
    fmt::print(
        "t={:6.1f}s  speed {:5.1f} km/h  engine {:4.0f} rpm  coolant {:5.1f} degC  "
        "wheels {:5.1f} {:5.1f} {:5.1f} {:5.1f}  tyre RL {:3.0f} kPa{}{}\n",
        t, value("vehicle_speed"), value("engine_speed"), value("coolant_temp"),
        value("wheel_speed_fl"), value("wheel_speed_fr"), value("wheel_speed_rl"),
        value("wheel_speed_rr"), value("tyre_pressure_rl"), not_good.empty() ? "" : "  |",
        not_good);
    std::fflush(stdout);
}

int run_console_demo(const std::string& path) {
    auto created = runtime::Session::open(path, {});
    if (!created) {
        fmt::print(stderr, "{}", created.error().str());
        return kInputError;
    }
    runtime::Session& session = **created;
    fmt::print(
        "Fovea demo: {} ({} signals). This build has no window yet, so the board is printed here.\n"
        "Press Ctrl-C to stop.\n\n",
        session.project().name, session.registry().size());
    run_session(session, {.interruptible = true, .periodically = [&] { print_board(session); }});
    print_run_summary(session);
    return kOk;
}

}  // namespace

int open_demo(char** argv) {
    if (gui::display_available()) return gui::open_window(demo_project_path(), 1, argv);
    return run_console_demo(demo_project_path());
}

}  // namespace fovea::runtime::app
