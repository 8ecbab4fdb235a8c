#include "adapters/can/log_index_file.h"

#include <unistd.h>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace fovea::adapters::can {

namespace {

constexpr std::string_view kMagic = "fovea-log-index 3";

std::uint64_t fnv1a(std::string_view bytes) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const char c : bytes) {
        h ^= static_cast<unsigned char>(c);
        h *= 0x100000001b3ull;
    }
    return h;
}

// The words of one line, each a number but the first.
class Fields {
  public:
    explicit Fields(std::string_view line) : rest_(line) {}
    std::string_view word() {
        while (!rest_.empty() && rest_.front() == ' ') rest_.remove_prefix(1);
        const auto end = rest_.find(' ');
        const std::string_view w = rest_.substr(0, end);
        rest_.remove_prefix(end == std::string_view::npos ? rest_.size() : end);
        return w;
    }
    template <class T>
    bool number(T& out, int base = 10) {
        const std::string_view w = word();
        const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), out, base);
        return !w.empty() && ec == std::errc{} && end == w.data() + w.size();
    }
    bool done() { return word().empty(); }

  private:
    std::string_view rest_;
};

models::Diagnostic damaged(const std::string& file, std::size_t line, std::string message) {
    return models::Diagnostic{models::Diagnostic::Level::Error, file, static_cast<int>(line), 1,
                              std::move(message)};
}

// An MDF4 entry's data group (ResumeCursor), on the line after its entry:
//   cursor RESTART REACHED NEWEST_NS DELIVERED_NS DELIVERED_AT DONE GROUPS
//          then per channel group: RECORDS VLSD_POSITION VLSD_OFFSET REPORTED
std::string format_cursor(const ResumeCursor& c) {
    std::string line =
        fmt::format("cursor {} {} {} {} {} {} {}", c.restart, c.reached, c.newest_ns,
                    c.delivered_ns, c.delivered_at, c.done ? 1 : 0, c.records_of.size());
    for (std::size_t g = 0; g < c.records_of.size(); ++g)
        line += fmt::format(" {} {} {} {}", c.records_of[g], c.variable[2 * g],
                            c.variable[2 * g + 1], c.reported[g]);
    return line + "\n";
}

bool parse_cursor(Fields& f, std::vector<ResumeCursor>& cursors) {
    ResumeCursor c;
    int done = 0;
    std::size_t groups = 0;
    if (!f.number(c.restart) || !f.number(c.reached) || !f.number(c.newest_ns) ||
        !f.number(c.delivered_ns) || !f.number(c.delivered_at) || !f.number(done) || done < 0 ||
        done > 1 || !f.number(groups) || groups > 65536)
        return false;
    c.done = done == 1;
    c.records_of.resize(groups);
    c.variable.resize(2 * groups);
    c.reported.resize(groups);
    for (std::size_t g = 0; g < groups; ++g)
        if (!f.number(c.records_of[g]) || !f.number(c.variable[2 * g]) ||
            !f.number(c.variable[2 * g + 1]) || !f.number(c.reported[g]) || c.reported[g] > 1)
            return false;
    cursors.push_back(std::move(c));
    return f.done();
}

// The entries as log_index.h promises them: from the start, offsets increasing within
// the log, times non-decreasing.
bool entries_consistent(const LogIndex& index) {
    for (std::size_t i = 0; i < index.entries.size(); ++i) {
        const LogIndexEntry& e = index.entries[i];
        if (e.at.offset > index.log.size) return false;
        // Data group parts belong to MDF4 entries (one per data group) and only to them.
        if (e.at.cursors.empty() == (index.format == LogFormat::Mdf4 && i > 0)) return false;
        if (i == 0) {
            if (e.at != ResumePoint{}) return false;
            continue;
        }
        const LogIndexEntry& before = index.entries[i - 1];
        // In file order: by offset, then (entries in one BLF container) by the byte in it,
        // then (MDF4, whose points all have offset 0) by the frames before it.
        if (std::tuple(e.at.offset, e.at.inner, e.at.line) <=
                std::tuple(before.at.offset, before.at.inner, before.at.line) ||
            e.t_ns < before.t_ns)
            return false;
    }
    return index.entries.size() <= index.frames;
}

std::filesystem::path cache_folder() {
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
        return std::filesystem::path(xdg) / "fovea";
    if (const char* home = std::getenv("HOME"); home && *home)
        return std::filesystem::path(home) / ".cache" / "fovea";
    return {};
}

// Writes `text` to `file` through a temporary file and a rename, so that a reader never
// sees half an index.
models::Expected<void> write_whole(const std::filesystem::path& file, const std::string& text) {
    const std::filesystem::path temporary =
        file.string() + fmt::format(".{}.tmp", static_cast<long>(::getpid()));
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (out) out.write(text.data(), static_cast<std::streamsize>(text.size()));
        if (!out || !out.flush()) {
            const int error = errno;
            std::error_code ignored;
            std::filesystem::remove(temporary, ignored);
            return models::unexpected(models::Diagnostic{
                .file = file.string(),
                .message = std::string("cannot write the index: ") + std::strerror(error)});
        }
    }
    std::error_code ec;
    std::filesystem::rename(temporary, file, ec);
    if (ec) {
        std::filesystem::remove(temporary, ec);
        return models::unexpected(models::Diagnostic{
            .file = file.string(), .message = "cannot write the index: " + ec.message()});
    }
    return {};
}

std::optional<std::string> read_whole(const std::filesystem::path& file) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) return std::nullopt;
    std::ifstream in(file, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream text;
    text << in.rdbuf();
    return std::move(text).str();
}

// Keeps `index` beside the log, or in the cache when that cannot be written.
void keep(const std::filesystem::path& log, KeptIndex& kept) {
    const std::string text = format_log_index(kept.index);
    auto beside = write_whole(index_beside(log), text);
    if (beside) {
        kept.file = index_beside(log);
        return;
    }
    const std::filesystem::path cached = index_in_cache(log);
    std::error_code ec;
    if (!cached.empty()) std::filesystem::create_directories(cached.parent_path(), ec);
    if (!cached.empty() && !ec && write_whole(cached, text)) {
        kept.file = cached;
        return;
    }
    kept.note += (kept.note.empty() ? "" : "; ") + beside.error().str() +
                 " (and the cache folder cannot be written either)";
}

}  // namespace

std::string format_log_index(const LogIndex& index) {
    std::string text = fmt::format(
        "{}\nformat {}\nlog {} {}\nframes {} {} {}\n", kMagic, log_format_name(index.format),
        index.log.size, index.log.mtime_ns, index.frames, index.first_t_ns, index.last_t_ns);
    for (const LogIndexEntry& e : index.entries) {
        text += fmt::format("entry {} {} {} {} {}\n", e.t_ns, e.at.offset, e.at.line, e.at.inner,
                            e.at.time_ns);
        for (const ResumeCursor& c : e.at.cursors) text += format_cursor(c);
    }
    text += fmt::format("end {} {:016x}\n", index.entries.size(), fnv1a(text));
    return text;
}

models::Expected<LogIndex> parse_log_index(std::string_view text, const std::string& file) {
    LogIndex index;
    std::size_t line_number = 0;
    std::size_t start = 0;
    while (start < text.size()) {
        const std::size_t newline = text.find('\n', start);
        if (newline == std::string_view::npos)
            return models::unexpected(damaged(file, line_number + 1, "the last line is cut off"));
        const std::string_view line = text.substr(start, newline - start);
        ++line_number;
        Fields f(line);
        const std::string_view key = f.word();
        bool ok = true;
        if (line_number == 1) {
            ok = line == kMagic;
        } else if (line_number == 2) {
            const auto format = key == "format" ? parse_log_format(f.word()) : std::nullopt;
            ok = format && f.done();
            if (format) index.format = *format;
        } else if (line_number == 3) {
            ok = key == "log" && f.number(index.log.size) && f.number(index.log.mtime_ns) &&
                 f.done();
        } else if (line_number == 4) {
            ok = key == "frames" && f.number(index.frames) && f.number(index.first_t_ns) &&
                 f.number(index.last_t_ns) && f.done();
        } else if (key == "entry") {
            LogIndexEntry e;
            ok = f.number(e.t_ns) && f.number(e.at.offset) && f.number(e.at.line) &&
                 f.number(e.at.inner) && f.number(e.at.time_ns) && f.done();
            index.entries.push_back(e);
        } else if (key == "cursor") {
            ok = !index.entries.empty() && parse_cursor(f, index.entries.back().at.cursors);
        } else if (key == "end") {
            std::size_t count = 0;
            std::uint64_t checksum = 0;
            if (!f.number(count) || !f.number(checksum, 16) || !f.done())
                return models::unexpected(damaged(file, line_number, "a damaged end line"));
            if (checksum != fnv1a(text.substr(0, start)))
                return models::unexpected(
                    damaged(file, line_number, "the checksum does not match"));
            if (count != index.entries.size() || newline + 1 != text.size() ||
                !entries_consistent(index))
                return models::unexpected(
                    damaged(file, line_number, "the entries do not make an index of the log"));
            return index;
        } else {
            ok = false;
        }
        if (!ok)
            return models::unexpected(
                damaged(file, line_number,
                        line_number == 1 ? "not a Fovea log index (version 3)" : "a damaged line"));
        start = newline + 1;
    }
    return models::unexpected(damaged(file, line_number, "the end line is missing"));
}

std::filesystem::path index_beside(const std::filesystem::path& log) {
    return log.string() + ".fovea-index";
}

std::filesystem::path index_in_cache(const std::filesystem::path& log) {
    const std::filesystem::path folder = cache_folder();
    if (folder.empty()) return {};
    std::error_code ec;
    std::filesystem::path absolute = std::filesystem::absolute(log, ec);
    if (ec) absolute = log;
    return folder / fmt::format("{}-{:016x}.fovea-index", log.filename().string(),
                                fnv1a(absolute.lexically_normal().string()));
}

models::Expected<KeptIndex> load_or_build_index(
    const std::filesystem::path& log, const std::function<void(std::uint64_t bytes)>& progress) {
    auto identity = identify_log(log);
    if (!identity) return models::unexpected(std::move(identity.error()));
    KeptIndex kept;
    for (const std::filesystem::path& file : {index_beside(log), index_in_cache(log)}) {
        if (file.empty()) continue;
        const auto text = read_whole(file);
        if (!text) continue;
        auto parsed = parse_log_index(*text, file.string());
        if (!parsed) {
            kept.note = parsed.error().str();
        } else if (parsed->log != *identity) {
            kept.note = file.string() + ": the log changed since it was indexed (size or time)";
        } else {
            kept.index = std::move(*parsed);
            kept.origin = KeptIndex::Origin::Reused;
            kept.file = file;
            kept.note.clear();
            return kept;
        }
        kept.origin = KeptIndex::Origin::Rebuilt;
    }
    auto built = build_log_index(log, progress);
    if (!built) return models::unexpected(std::move(built.error()));
    kept.index = std::move(*built);
    keep(log, kept);
    return kept;
}

}  // namespace fovea::adapters::can
