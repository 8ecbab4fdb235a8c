// [record]: recording live CAN buses as candump logs.

#include <fmt/format.h>

#include "runtime/byte_size.h"
#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

void read_record(TomlReader& top, Project& p, const LoadContext& ctx) {
    const toml::table* t = top.table("record");
    if (!t) return;
    TomlReader r(*t, "[record]", ctx.file, ctx.diagnostics);
    adapters::can::RecordSettings& rec = p.record;
    rec.where = r.where();
    if (auto d = r.string("dir")) rec.dir = ctx.resolve(*t->get("dir"), "dir", *d).value_or("");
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
            const auto bytes = parse_byte_size(*text);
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
