#pragma once
// Project -> TOML: the inverse of load_project() (project.h). What write_project()
// writes, load_project() reads back to an equal Project (Project::operator==); keys at
// their default values are left out, so a written file holds what a person would have
// written. Paths are written relative to the folder the file is written to. Comments
// come from a ProjectComments (project_comments.h) when one is given; comments and
// layout of an existing file are not kept: edits of a file people wrote go through its
// text (docs/architecture.md, "Project files").

#include <filesystem>
#include <string>
#include <variant>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/project.h"
#include "runtime/project_comments.h"

namespace fovea::runtime {

// The TOML text of `project`, for a file in folder `dir`, with `comments` (may be null).
std::string write_project(const Project& project, const std::filesystem::path& dir,
                          const ProjectComments* comments = nullptr);

// The [[anchor]] and [[group]] tables of `project` alone, with `comments` (may be null):
// what `fovea new --from` appends to a file people wrote, whose own text it keeps.
std::string write_board(const Project& project, const ProjectComments* comments = nullptr);

// Writes `project` to `file` atomically: a temporary file beside it, flushed to disk,
// then renamed over `file`, so a crash leaves either the old file or the new one.
// Errors name the file and what failed.
models::Expected<std::monostate, models::Diagnostic> save_project(
    const Project& project, const std::filesystem::path& file,
    const ProjectComments* comments = nullptr);

}  // namespace fovea::runtime
