#pragma once
// `fovea render --log LOG --panel explore`: the explore panel with the project's brushes
// (issue #22 item 6). GUI thread (a QApplication exists).

#include <cstdint>
#include <string>

#include "runtime/app/cli_values.h"
#include "runtime/app/replay_setup.h"

namespace fovea::runtime::app {

struct ExploreRender {
    std::string project;
    std::int64_t cursor_ns = 0;  // the data time rendered: its item is highlighted
    PixelSize size;
    double dpr = 1.0;
    std::string out;
};

// The axes are the signals the project's [[brush]] name, in order; the focus is their
// union (Lukasiewicz or). Returns the exit code; errors are printed.
int render_explore_panel(const ExploreRender& r, const ReplayLogs& logs);

}  // namespace fovea::runtime::app
