// edit_project_text(): three layouts of tables (detail/table_regions.h): the original
// file's, the writer's text of the project as loaded (W0) and of the edited project
// (W1). Each original table is paired with its W0 text (by name where the tables have
// names, else by their order); a W1 table whose text equals its W0 text is left alone,
// one whose text differs replaces the original table's lines, one with no partner is
// added, and an original table no W1 table takes is removed.

#include "runtime/project_edit.h"

#include <algorithm>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "runtime/atomic_file.h"
#include "runtime/detail/table_regions.h"
#include "runtime/project_writer.h"

namespace fovea::runtime {

namespace {

using detail::TableLayout;
using detail::TableRegion;
using Error = models::Unexpected<models::Diagnostic>;

constexpr const char* kWayOut =
    "nothing was written; File > Save project as... writes the whole file";

Error failure(const Project& p, std::string message, int line = 0) {
    return models::unexpected(
        models::Diagnostic{.file = p.file.string(), .line = line, .message = std::move(message)});
}

std::string describe(const TableRegion& t) {
    const std::string table = t.array ? fmt::format("[[{}]]", t.key) : fmt::format("[{}]", t.key);
    return t.array && t.name ? fmt::format("{} '{}'", table, *t.name) : table;
}

// A table of the original file and the writer's text of it as loaded (none when the
// writer leaves it out: a table that holds only defaults).
struct Slot {
    const TableRegion* region = nullptr;
    std::optional<std::string> loaded;
    bool taken = false;
};

bool unique_names(const std::vector<const TableRegion*>& tables) {
    std::set<std::string> seen;
    for (const auto* t : tables)
        if (!t->name || !seen.insert(*t->name).second) return false;
    return true;
}

// Pairs every original table with its W0 text; a W0 table with no original one means
// the file is not the one the project was loaded from.
models::Expected<std::vector<Slot>, models::Diagnostic> pair_slots(const TableLayout& original,
                                                                   const TableLayout& loaded,
                                                                   const Project& project) {
    std::vector<Slot> slots;
    for (const auto& t : original.tables) slots.push_back(Slot{.region = &t});
    std::set<std::string> keys;
    for (const auto& t : loaded.tables) keys.insert(t.key);
    for (const auto& key : keys) {
        std::vector<Slot*> mine;
        std::vector<const TableRegion*> originals, written;
        for (auto& s : slots)
            if (s.region->key == key) mine.push_back(&s), originals.push_back(s.region);
        for (const auto& t : loaded.tables)
            if (t.key == key) written.push_back(&t);
        const bool by_name = unique_names(originals) && unique_names(written);
        for (std::size_t i = 0; i < written.size(); ++i) {
            Slot* partner = nullptr;
            for (std::size_t j = 0; j < mine.size() && !partner; ++j)
                if (by_name ? originals[j]->name == written[i]->name : j == i) partner = mine[j];
            if (!partner || partner->loaded)
                return failure(project,
                               fmt::format("cannot save in place: the file's {} tables do not "
                                           "match the project loaded from it; {}",
                                           key, kWayOut));
            partner->loaded = loaded.text(*written[i]);
        }
    }
    return slots;
}

struct Edit {
    std::size_t begin = 0;  // lines [begin, end) of the original are replaced by text
    std::size_t end = 0;
    std::string text;
};

models::Expected<void, models::Diagnostic> separable(const TableRegion& t, const Project& p) {
    if (t.separable) return {};
    return failure(p,
                   fmt::format("cannot save in place: {} is written as an inline table, as dotted "
                               "keys or split by another table, so it cannot be rewritten on its "
                               "own; {}",
                               describe(t), kWayOut),
                   static_cast<int>(t.header + 1));
}

// The edits that turn the original into the edited project's file, in no order.
models::Expected<std::vector<Edit>, models::Diagnostic> plan_edits(const TableLayout& original,
                                                                   std::vector<Slot>& slots,
                                                                   const TableLayout& edited,
                                                                   const Project& p) {
    std::vector<Edit> edits;
    const TableRegion* cursor = nullptr;  // the last original table kept or rewritten
    for (const auto& t : edited.tables) {
        const std::string text = edited.text(t);
        Slot* slot = nullptr;
        for (auto& s : slots)
            if (!slot && !s.taken && s.region->key == t.key && s.loaded == text) slot = &s;
        if (slot) {
            slot->taken = true;
            cursor = slot->region;
            continue;
        }
        for (auto& s : slots)
            if (!slot && !s.taken && s.region->key == t.key &&
                (t.array ? s.loaded && s.region->name == t.name : !t.array))
                slot = &s;
        if (slot) {
            slot->taken = true;
            if (auto ok = separable(*slot->region, p); !ok) return models::unexpected(ok.error());
            edits.push_back({slot->region->header, slot->region->last + 1, text});
            cursor = slot->region;
            continue;
        }
        if (cursor) {
            edits.push_back({cursor->tail + 1, cursor->tail + 1, "\n" + text});
        } else {
            const std::size_t at =
                original.tables.empty() ? original.lines.size() : original.tables.front().comment;
            edits.push_back(
                {at, at, at == original.lines.size() && at > 0 ? "\n" + text : text + "\n"});
        }
    }
    for (std::size_t i = 0; i < slots.size(); ++i) {
        const Slot& s = slots[i];
        if (s.taken || !s.loaded) continue;
        if (auto ok = separable(*s.region, p); !ok) return models::unexpected(ok.error());
        // Cut with its own comment lines and the blank lines that separate it from the
        // table before, so the blank line after it separates what remains.
        const std::size_t floor = i == 0 ? 0 : slots[i - 1].region->tail + 1;
        std::size_t begin = s.region->comment;
        while (begin > floor &&
               original.lines[begin - 1].find_first_not_of(" \t\r\n") == std::string_view::npos)
            --begin;
        edits.push_back({begin, s.region->tail + 1, {}});
    }
    return edits;
}

std::string apply_edits(const TableLayout& original, std::vector<Edit> edits) {
    std::stable_sort(edits.begin(), edits.end(), [](const Edit& a, const Edit& b) {
        return a.begin != b.begin ? a.begin < b.begin : a.end < b.end;
    });
    const bool crlf = !original.lines.empty() && original.lines.front().ends_with("\r\n");
    std::string out;
    std::size_t next = 0;
    auto copy_to = [&](std::size_t line) {
        for (; next < line && next < original.lines.size(); ++next) out += original.lines[next];
    };
    for (const auto& e : edits) {
        copy_to(e.begin);
        std::string text = e.text;
        if (!text.empty() && !out.empty() && out.back() != '\n') out += crlf ? "\r\n" : "\n";
        if (crlf)
            for (std::size_t at = 0; (at = text.find('\n', at)) != std::string::npos; at += 2)
                text.insert(at, 1, '\r');
        out += text;
        next = std::max(next, e.end);
    }
    copy_to(original.lines.size());
    return out;
}

}  // namespace

models::Expected<std::string, models::Diagnostic> edit_project_text(std::string_view original,
                                                                    const Project& loaded,
                                                                    const Project& edited) {
    const std::string shown = loaded.file.string();
    auto source = detail::table_layout(original, shown);
    if (!source) return models::unexpected(source.error());
    const std::string loaded_text = write_project(loaded, loaded.dir);
    const std::string edited_text = write_project(edited, loaded.dir);
    auto as_loaded = detail::table_layout(loaded_text, shown);
    auto as_edited = detail::table_layout(edited_text, shown);
    if (!as_loaded || !as_edited)
        return failure(loaded,
                       "cannot save in place: the project writer wrote TOML that does not "
                       "parse (a bug); " +
                           std::string(kWayOut));
    auto slots = pair_slots(*source, *as_loaded, loaded);
    if (!slots) return models::unexpected(slots.error());
    auto edits = plan_edits(*source, *slots, *as_edited, loaded);
    if (!edits) return models::unexpected(edits.error());
    std::string text = apply_edits(*source, std::move(*edits));
    // The check that nothing is lost: the new text must say exactly what was edited.
    auto reread = load_project_text(text, loaded.file);
    if (!reread)
        return failure(loaded, fmt::format("cannot save in place: the edited file would not load "
                                           "({}); {}",
                                           reread.error().str(), kWayOut));
    if (!(*reread == edited))
        return failure(loaded, fmt::format("cannot save in place: the edited file would not give "
                                           "the edited project back; {}",
                                           kWayOut));
    return text;
}

std::filesystem::path backup_path(const std::filesystem::path& file) {
    return file.string() + ".bak";
}

models::Expected<std::string, models::Diagnostic> save_in_place(std::string_view original,
                                                                const Project& loaded,
                                                                const Project& edited) {
    const std::filesystem::path& file = loaded.file;
    std::ifstream in(file, std::ios::binary);
    std::stringstream now;
    now << in.rdbuf();
    if (!in || now.str() != original)
        return failure(loaded,
                       "cannot save in place: the file changed on disk since it was opened (or "
                       "is gone); nothing was written: save the edits with File > Save project "
                       "as..., or reopen the file to edit what it holds now");
    auto text = edit_project_text(original, loaded, edited);
    if (!text) return text;
    if (*text == original) return text;
    if (auto kept = write_file_atomically(backup_path(file), original); !kept)
        return failure(loaded, "cannot save in place: keeping the previous version: " +
                                   kept.error().message + "; nothing was written");
    if (auto written = write_file_atomically(file, *text); !written)
        return failure(loaded, "cannot save the project: " + written.error().message);
    return text;
}

}  // namespace fovea::runtime
