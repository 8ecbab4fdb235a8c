#pragma once
// Replacing a file so that a crash, a full disk or a kill leaves either the old file or
// the whole new one under its name, never a part of either: the text goes to a
// temporary file in the same folder (a rename is atomic only within one file system),
// is flushed to disk, renamed over the file, and the folder is flushed so the rename
// itself survives a power cut (rename(2), fsync(2)). Any thread.

#include <filesystem>
#include <string_view>

#include "models/diagnostic.h"
#include "models/expected.h"

namespace fovea::runtime {

// Writes `text` to `file` atomically. On failure the temporary file is removed, `file`
// is as it was, and the error names the file and says "<step> <temporary>: <reason>;
// the file is unchanged" (callers put what they were doing in front).
models::Expected<void, models::Diagnostic> write_file_atomically(const std::filesystem::path& file,
                                                                 std::string_view text);

}  // namespace fovea::runtime
