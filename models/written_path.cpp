#include "models/written_path.h"

#include <algorithm>
#include <system_error>

namespace fovea::models {

namespace {
bool starts_with(const std::filesystem::path& path, const std::filesystem::path& prefix) {
    const auto [end, ignored] =
        std::mismatch(prefix.begin(), prefix.end(), path.begin(), path.end());
    return end == prefix.end();
}
}  // namespace

WrittenPath resolve_written_path(const std::filesystem::path& folder,
                                 const std::filesystem::path& written) {
    namespace fs = std::filesystem;
    WrittenPath out;
    if (written.is_absolute()) {
        out.path = written;
        out.absolute = true;
        return out;
    }
    const fs::path base = folder.empty() ? fs::path(".") : folder;
    out.path = (base / written).lexically_normal();
    // Lexically first: "a/../../b" normalises to "../b", which leaves whatever is on disk.
    const fs::path inner = written.lexically_normal();
    if (!inner.empty() && *inner.begin() == "..") {
        out.escape = PathEscape::Parent;
        return out;
    }
    // Then on disk: every link on the way is followed (weakly_canonical), and what it
    // reaches must still lie under the folder, itself with its links followed.
    // A path the file system cannot follow (a name too long, a loop of links, a folder
    // it may not search) is refused too, since nothing says where it leads, but with
    // the file system's reason: calling it a link out would send the user looking for
    // a link that is not there.
    std::error_code ec;
    const fs::path real_base = fs::weakly_canonical(base, ec);
    const fs::path real_target = ec ? fs::path() : fs::weakly_canonical(out.path, ec);
    if (ec) {
        out.escape = PathEscape::Unresolved;
        out.error = ec.message();
    } else if (!starts_with(real_target, real_base)) {
        out.escape = PathEscape::Link;
    }
    return out;
}

std::string escape_reason(const WrittenPath& path) {
    switch (path.escape) {
        case PathEscape::None:
            return {};
        case PathEscape::Parent:
            return "through '..'";
        case PathEscape::Link:
            return "through a symbolic link";
        case PathEscape::Unresolved:
            return "which cannot be followed on disk: " + path.error;
    }
    return {};
}

}  // namespace fovea::models
