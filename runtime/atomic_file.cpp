#include "runtime/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

namespace fovea::runtime {

models::Expected<void, models::Diagnostic> write_file_atomically(const std::filesystem::path& file,
                                                                 std::string_view text) {
    const std::filesystem::path dir =
        file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
    const std::filesystem::path temporary = file.string() + ".saving";
    auto failed = [&](const char* what) {
        const int error = errno;
        ::unlink(temporary.c_str());
        return models::unexpected(
            models::Diagnostic{.file = file.string(),
                               .message = fmt::format("{} {}: {}; the file is unchanged", what,
                                                      temporary.string(), std::strerror(error))});
    };
    // The temporary is made new, never reused: a name left by a killed save, or a
    // symbolic link someone put there, is unlinked (the link itself, not what it names),
    // and O_CREAT | O_EXCL | O_NOFOLLOW refuses whatever appears in its place before the
    // open, so the text never goes through a link into another file (open(2)).
    ::unlink(temporary.c_str());  // usually there is none; what cannot go, the open refuses
    const int fd =
        ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) return failed("creating");
    for (std::size_t done = 0; done < text.size();) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int error = errno;
            ::close(fd);
            errno = error;
            return failed("writing");
        }
        done += static_cast<std::size_t>(n);
    }
    // Flushed before the rename, so that after a crash the name holds the old file or the
    // whole new one, never a file whose blocks never reached the disk.
    if (::fsync(fd) != 0) {
        const int error = errno;
        ::close(fd);
        errno = error;
        return failed("flushing");
    }
    if (::close(fd) != 0) return failed("closing");
    if (::rename(temporary.c_str(), file.c_str()) != 0) return failed("renaming");
    // The rename itself is durable once the folder is flushed.
    if (const int d = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); d >= 0) {
        ::fsync(d);
        ::close(d);
    }
    return {};
}

}  // namespace fovea::runtime
