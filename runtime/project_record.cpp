// [record]: recording live CAN buses as candump logs.

#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

namespace {

// "64MB", "1.5GiB", "500kB", "4096" (bytes); decimal and binary units as IEC 80000-13.
std::optional<std::uint64_t> parse_size(const std::string& text) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || !std::isfinite(value) || value < 0) return std::nullopt;
    std::string unit(end);
    while (!unit.empty() && unit.front() == ' ') unit.erase(unit.begin());
    static const std::pair<const char*, double> kUnits[] = {{"", 1},
                                                            {"B", 1},
                                                            {"kB", 1e3},
                                                            {"KB", 1e3},
                                                            {"MB", 1e6},
                                                            {"GB", 1e9},
                                                            {"KiB", 1024.0},
                                                            {"MiB", 1024.0 * 1024},
                                                            {"GiB", 1024.0 * 1024 * 1024}};
    for (const auto& [name, factor] : kUnits)
        if (unit == name) {
            const double bytes = value * factor;
            if (bytes > 1e18) return std::nullopt;
            return static_cast<std::uint64_t>(std::llround(bytes));
        }
    return std::nullopt;
}

}  // namespace

void read_record(TomlReader& top, Project& p, const LoadContext& ctx) {
    const toml::table* t = top.table("record");
    if (!t) return;
    TomlReader r(*t, "[record]", ctx.file, ctx.diagnostics);
    adapters::can::RecordSettings& rec = p.record;
    rec.where = r.where();
    if (auto d = r.string("dir")) rec.dir = ctx.resolve(*d);
    if (auto f = r.duration("flush")) {
        if (*f <= 0)
            r.error(*t->get("flush"), "'flush' in [record] must be longer than zero");
        else
            rec.recorder.flush_ns = *f;
    }
    if (const toml::node* size = t->get("rotate_size")) {
        if (size->is_integer()) {
            const auto bytes = r.integer("rotate_size");
            if (bytes && *bytes < 4096)
                r.error(*size, "'rotate_size' in [record] must be at least 4096 bytes");
            else if (bytes)
                rec.recorder.rotate_bytes = static_cast<std::uint64_t>(*bytes);
        } else if (auto text = r.string("rotate_size")) {
            const auto bytes = parse_size(*text);
            if (!bytes)
                r.error(
                    *size,
                    fmt::format("'rotate_size' \"{}\" is not a size (try \"64MB\", \"1GiB\" or a "
                                "number of bytes)",
                                *text));
            else if (*bytes < 4096)
                r.error(*size, "'rotate_size' in [record] must be at least 4096 bytes");
            else
                rec.recorder.rotate_bytes = *bytes;
        }
    }
    if (auto every = r.duration("rotate_every")) {
        if (*every < 1'000'000'000)
            r.error(*t->get("rotate_every"), "'rotate_every' in [record] must be at least 1s");
        else
            rec.recorder.rotate_ns = *every;
    }
    rec.recorder.sync = r.boolean("sync").value_or(false);
    r.finish();
}

}  // namespace fovea::runtime::detail
