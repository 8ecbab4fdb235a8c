#pragma once
// Where a path written in a file (a project, a volume header) leads, and whether it stays
// in that file's folder. This is the one path rule every loader applies
// (docs/project-file.md "Paths"), so that a file from elsewhere cannot make Fovea read or
// write beyond what it names: a relative path resolves against the file's folder, and
// one that leaves the folder, through ".." or through a symbolic link inside it, is an
// escape the caller refuses unless the user allowed it.

#include <filesystem>
#include <string>

namespace fovea::models {

enum class PathEscape {
    None,        // inside the folder, or written absolute
    Parent,      // a ".." leads out of the folder
    Link,        // a symbolic link on the way points out of the folder
    Unresolved,  // the file system cannot say where it leads (WrittenPath::error says why)
};

struct WrittenPath {
    // The folder joined with what was written, lexically normal; as written when absolute.
    std::filesystem::path path;
    bool absolute = false;  // written absolute: named by the user, nothing to confine
    PathEscape escape = PathEscape::None;
    std::string error;  // Unresolved: the file system's reason ("File name too long")
};

WrittenPath resolve_written_path(const std::filesystem::path& folder,
                                 const std::filesystem::path& written);

// "through '..'", "through a symbolic link" or "which cannot be followed on disk:
// <reason>", for messages; empty for None.
std::string escape_reason(const WrittenPath& path);

}  // namespace fovea::models
