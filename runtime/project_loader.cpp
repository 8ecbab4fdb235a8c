// load_project(): the file as a whole, and what its sections share.

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "models/written_path.h"
#include "runtime/detail/project_sections.h"
#include "runtime/project.h"
#include "runtime/project_writer.h"

namespace fovea::runtime {

namespace detail {

std::optional<std::filesystem::path> LoadContext::resolve(const toml::node& at,
                                                          std::string_view key,
                                                          const std::string& written) const {
    const models::WrittenPath path = models::resolve_written_path(dir, written);
    const bool unresolved = path.escape == models::PathEscape::Unresolved;
    if (path.escape != models::PathEscape::None && !allow_outside) {
        error(
            location_of(at.source(), file),
            fmt::format("'{}' = \"{}\" {} the project's folder '{}' ({}): write the "
                        "path absolute, or set allow_outside = true in [project]",
                        key, written, unresolved ? "cannot be checked to stay in" : "leads out of",
                        dir.string(), models::escape_reason(path)));
        return std::nullopt;
    }
    return path.path;
}

void UniqueNames::add(const std::string& name, const Location& where) {
    const auto [it, inserted] = seen_.emplace(name, where);
    if (!inserted)
        ctx_.error(where, fmt::format("{} '{}' is defined twice (first at line {})", kind_, name,
                                      it->second.line));
}

namespace {
bool valid_name(const std::string& name) {
    if (name.empty()) return false;
    for (char c : name)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-'))
            return false;
    return true;
}
}  // namespace

std::string read_name(TomlReader& r, const char* kind) {
    auto name = r.string("name", true);
    if (!name) return {};
    if (!valid_name(*name))
        r.error_here(fmt::format("{} name \"{}\" may use only letters, digits, '_', '.' and '-'",
                                 kind, *name));
    r.rename(fmt::format("[[{}]] '{}'", kind, *name));
    return *name;
}

void read_project(TomlReader& top, Project& p, const LoadContext& ctx) {
    const toml::table* t = top.table("project");
    if (!t) return;
    TomlReader r(*t, "[project]", ctx.file, ctx.diagnostics);
    p.name = r.string("name").value_or("");
    p.description = r.string("description").value_or("");
    if (auto h = r.duration("history")) {
        if (*h <= 0)
            r.error(*t->get("history"), "'history' in [project] must be longer than zero");
        else
            p.history_ns = *h;
    }
    if (auto f = r.number("stale_factor")) {
        if (*f < 1.0)
            r.error(*t->get("stale_factor"), "'stale_factor' in [project] must be at least 1");
        else
            p.stale_factor = *f;
    }
    if (auto m = r.string("model")) {
        p.model = ctx.resolve(*t->get("model"), "model", *m);
        if (const std::string why = p.model ? file_problem(*p.model) : ""; !why.empty())
            r.error(*t->get("model"), fmt::format("the 3D model '{}' {}", p.model->string(), why));
    }
    if (auto b = r.string("backdrop")) {
        const toml::node& node = *t->get("backdrop");
        p.backdrop = ctx.resolve(node, "backdrop", *b);
        p.backdrop_where = location_of(node.source(), ctx.file);
        if (p.model)
            r.error(node,
                    "'model' and 'backdrop' in [project] exclude each other: a board shows "
                    "either a 3D model or a 2D backdrop");
        else if (const std::string why = p.backdrop ? file_problem(*p.backdrop) : ""; !why.empty())
            r.error(node, fmt::format("the backdrop '{}' {}", p.backdrop->string(), why));
    }
    if (auto e = r.boolean("editable")) p.editable = *e;
    // Read before any section (parse_project gives it to the context); here it is checked
    // and kept, so that the writer writes it back.
    if (auto a = r.boolean("allow_outside")) p.allow_outside = *a;
    r.finish();
}

}  // namespace detail

namespace {

Project parse_project(const toml::table& root, const std::filesystem::path& file,
                      models::Diagnostics& diagnostics) {
    const std::string shown = file.string();
    Project project;
    project.file = file;
    project.dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
    // [project] allow_outside decides how every path in the file resolves, so it is
    // taken before any section; read_project() checks its type.
    const toml::node_view allow = root["project"]["allow_outside"];
    const detail::LoadContext ctx{shown, project.dir, diagnostics,
                                  allow.is_boolean() && allow.value_or(false)};
    detail::TomlReader top(root, "the project file", shown, diagnostics);
    detail::read_project(top, project, ctx);
    detail::read_views(top, project, ctx);
    detail::read_buses(top, project, ctx);
    detail::read_record(top, project, ctx);
    detail::read_devices(top, project, ctx);
    detail::read_signals(top, project, ctx);
    detail::read_alarms(top, project, ctx);
    detail::read_doi(top, project, ctx);
    detail::read_scene(top, project, ctx);
    detail::read_groups(top, project, ctx);
    detail::check_views(project, ctx);
    detail::read_volume(top, project, ctx);
    detail::read_sdof(top, project, ctx);
    detail::read_brushes(top, project, ctx);
    top.finish();
    return project;
}

// FOVEA_CHECK_WRITER=1 (every test sets it): each project loaded is also written
// (project_writer.h) and read back, and must come back equal, so that the writer is
// checked on every project any test or command loads, not only on a list of its own.
void check_round_trip(const Project& project, models::Diagnostics& diagnostics) {
    const char* check = std::getenv("FOVEA_CHECK_WRITER");
    if (!check || std::string_view(check) != "1") return;
    const std::string text = write_project(project, project.dir);
    toml::table root;
    try {
        root = toml::parse(text, project.file.string());
    } catch (const toml::parse_error& e) {
        diagnostics.error(project.file.string(), 0, 0,
                          fmt::format("the project writer wrote TOML that does not parse ({}):\n{}",
                                      e.description(), text));
        return;
    }
    models::Diagnostics again;
    const Project reread = parse_project(root, project.file, again);
    if (again.has_errors() || !(reread == project))
        diagnostics.error(project.file.string(), 0, 0,
                          fmt::format("the project writer does not give this project back{}{}:\n{}",
                                      again.has_errors() ? ": " : "", again.str(), text));
}

}  // namespace

bool planar_board(const Project& project) {
    return project.backdrop || std::any_of(project.anchors.begin(), project.anchors.end(),
                                           [](const models::scene::Anchor& a) { return a.planar; });
}

models::Expected<Project, models::Diagnostics> load_project(const std::filesystem::path& file) {
    models::Diagnostics diagnostics;
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec)) {  // opens, and reads as an empty project
        diagnostics.error(file.string(), 0, 0, "is a folder, not a project file");
        return models::unexpected(std::move(diagnostics));
    }
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        diagnostics.error(file.string(), 0, 0,
                          detail::path_exists(file) ? "cannot read the file" : "no such file");
        return models::unexpected(std::move(diagnostics));
    }
    std::stringstream content;
    content << in.rdbuf();
    return load_project_text(content.str(), file);
}

models::Expected<Project, models::Diagnostics> load_project_text(
    std::string_view text, const std::filesystem::path& file) {
    models::Diagnostics diagnostics;
    const std::string shown = file.string();
    toml::table root;
    try {
        root = toml::parse(text, shown);
    } catch (const toml::parse_error& e) {
        const auto& where = e.source().begin;
        diagnostics.error(shown, static_cast<int>(where.line), static_cast<int>(where.column),
                          std::string(e.description()));
        return models::unexpected(std::move(diagnostics));
    }
    Project project = parse_project(root, file, diagnostics);
    if (!diagnostics.has_errors()) check_round_trip(project, diagnostics);
    if (diagnostics.has_errors()) return models::unexpected(std::move(diagnostics));
    return project;
}

}  // namespace fovea::runtime
