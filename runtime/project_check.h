#pragma once
// An edit made in the window checked exactly as a file is (issue #20 item 5): the edited
// project is written by the project writer and read back by the loader, so every rule of
// the loader (ranges, level kinds and their needs, paths that exist) applies to it, and
// what comes back is the project as a file holding the edit loads. The messages are the
// loader's; their locations point into that written text, not into the user's file.
// Plain functions: any thread.

#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/project.h"

namespace fovea::runtime {

// `project` as load_project() reads write_project()'s text of it (in the project's
// folder, so relative paths resolve as they would in its file).
models::Expected<Project, models::Diagnostics> reread_project(const Project& project);

}  // namespace fovea::runtime
