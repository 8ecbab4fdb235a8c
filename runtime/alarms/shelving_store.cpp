#include "runtime/alarms/shelving_store.h"

#include <charconv>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "runtime/atomic_file.h"

namespace fovea::runtime::alarms {

namespace {

constexpr std::string_view kHeader =
    "# fovea shelved alarms: alarm, kind, until_ns, active, shelved_at_ns, user, reason "
    "(tab-separated)\n";

// Operators type reasons; tabs and line breaks would break the format.
std::string escape(std::string_view s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '\\':
                out += "\\\\";
                break;
            case '\t':
                out += "\\t";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\r':
                out += "\\r";
                break;
            default:
                out += c;
        }
    }
    return out;
}

std::string unescape(std::string_view s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] != '\\' || i + 1 == s.size()) {
            out += s[i];
            continue;
        }
        const char c = s[++i];
        out += c == 't' ? '\t' : c == 'n' ? '\n' : c == 'r' ? '\r' : c;
    }
    return out;
}

std::vector<std::string_view> split_tabs(std::string_view line) {
    std::vector<std::string_view> fields;
    std::size_t start = 0;
    for (;;) {
        const auto tab = line.find('\t', start);
        fields.push_back(line.substr(start, tab == std::string_view::npos ? tab : tab - start));
        if (tab == std::string_view::npos) return fields;
        start = tab + 1;
    }
}

bool parse_int(std::string_view s, std::int64_t& out) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc{} && end == s.data() + s.size();
}

}  // namespace

models::Expected<std::vector<ShelvedRecord>, models::Diagnostics> load_shelving(
    const std::filesystem::path& file) {
    std::vector<ShelvedRecord> records;
    models::Diagnostics diagnostics;
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        if (!std::filesystem::exists(file)) return records;
        diagnostics.error(file.string(), 0, 0, "cannot read the shelving file");
        return models::unexpected(std::move(diagnostics));
    }
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        if (line.empty() || line[0] == '#') continue;
        const auto fields = split_tabs(line);
        auto fail = [&](std::string message) {
            diagnostics.error(file.string(), number, 1, std::move(message));
        };
        if (fields.size() != 7) {
            fail(fmt::format(
                "expected 7 tab-separated fields (alarm, kind, until_ns, active, shelved_at_ns, "
                "user, reason), got {}",
                fields.size()));
            continue;
        }
        ShelvedRecord r;
        r.alarm = std::string(fields[0]);
        if (fields[1] == "timed")
            r.kind = ShelveKind::Timed;
        else if (fields[1] == "one_shot")
            r.kind = ShelveKind::OneShot;
        else {
            fail(fmt::format("kind must be timed or one_shot, not \"{}\"", fields[1]));
            continue;
        }
        std::int64_t active = 0;
        if (!parse_int(fields[2], r.until_ns) || !parse_int(fields[3], active) ||
            (active != 0 && active != 1) || !parse_int(fields[4], r.shelved_at_ns)) {
            fail("until_ns and shelved_at_ns must be integers and active 0 or 1");
            continue;
        }
        r.active = active == 1;
        r.user = unescape(fields[5]);
        r.reason = unescape(fields[6]);
        records.push_back(std::move(r));
    }
    if (diagnostics.has_errors()) return models::unexpected(std::move(diagnostics));
    return records;
}

std::string save_shelving(const std::filesystem::path& file,
                          const std::vector<ShelvedRecord>& records) {
    std::string text(kHeader);
    for (const auto& r : records)
        text += fmt::format("{}\t{}\t{}\t{}\t{}\t{}\t{}\n", r.alarm, to_string(r.kind), r.until_ns,
                            r.active ? 1 : 0, r.shelved_at_ns, escape(r.user), escape(r.reason));
    // Flushed to disk before and after the rename (atomic_file.h): a power cut after a
    // shelving leaves the old list or the new one, never an empty file.
    if (auto written = write_file_atomically(file, text); !written) return written.error().str();
    return {};
}

}  // namespace fovea::runtime::alarms
