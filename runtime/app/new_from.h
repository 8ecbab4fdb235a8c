#pragma once
// fovea new OUT.toml --from PROJECT.toml (issue #25, item 2): PROJECT's text byte for
// byte, comments included, with the board it opens on (runtime/authoring/
// generated_board.h) appended as ordinary [[anchor]] and [[group]] tables, written by
// the project writer. So a generated board becomes the user's to edit.

#include <filesystem>

namespace fovea::runtime::app {

// Writes OUT (overwriting it only with `force`); refuses a PROJECT that has groups
// already or whose sources give nothing to show, and an OUT whose folder would resolve
// PROJECT's relative paths to other files. Nothing is written on an error. Returns the
// exit code.
int new_from_project(const std::filesystem::path& out, const std::filesystem::path& from,
                     bool force);

}  // namespace fovea::runtime::app
