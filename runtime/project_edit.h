#pragma once
// Saving an edited project in place (Ctrl+S in the window): the file a person wrote keeps
// every table that did not change, every comment and every blank line byte for byte;
// only the tables that changed are rewritten, at the lines toml++ reports for them, by the
// project writer (project_writer.h). Tables added are put after the table that precedes
// them in the writer's order (their section's place), tables removed are cut with the
// comment lines directly above them. The whole file is never regenerated: a file whose
// changed table cannot be rewritten on its own (an inline table, a table split by
// another) is an error, and Save as (save_project()) is the way out.
// Plain functions: any thread.

#include <filesystem>
#include <string>
#include <string_view>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/project.h"

namespace fovea::runtime {

// The text of `original` (the file `loaded` was loaded from) with `edited`'s changes.
// Checked before it is returned: it loads back to a Project equal to `edited`.
models::Expected<std::string, models::Diagnostic> edit_project_text(std::string_view original,
                                                                    const Project& loaded,
                                                                    const Project& edited);

// Saves `edited` over `loaded.file`: refuses when the file no longer holds `original`
// (changed on disk since it was opened), keeps `original` as FILE.bak, then writes the
// edited text atomically (atomic_file.h). Returns the text now in the file (the next
// save's `original`). On any error nothing is written and the error says what to do.
models::Expected<std::string, models::Diagnostic> save_in_place(std::string_view original,
                                                                const Project& loaded,
                                                                const Project& edited);

// FILE.bak, where save_in_place() keeps the previous version.
std::filesystem::path backup_path(const std::filesystem::path& file);

}  // namespace fovea::runtime
