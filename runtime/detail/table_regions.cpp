// table_layout(): toml++ gives every node the line its source begins and ends on; a
// table's own position is its [header] line (or, for a table made implicitly by a dotted
// key, that key's line). The lines between the units are comments and blank lines.

#include "runtime/detail/table_regions.h"

#include <algorithm>

#include <toml++/toml.h>

namespace fovea::runtime::detail {

namespace {

std::string_view trimmed(std::string_view line) {
    const auto begin = line.find_first_not_of(" \t\r\n");
    if (begin == std::string_view::npos) return {};
    return line.substr(begin, line.find_last_not_of(" \t\r\n") - begin + 1);
}

bool is_comment(std::string_view line) {
    return trimmed(line).starts_with('#');
}

std::vector<std::string_view> split_lines(std::string_view text) {
    std::vector<std::string_view> lines;
    while (!text.empty()) {
        const auto end = text.find('\n');
        const std::size_t length = end == std::string_view::npos ? text.size() : end + 1;
        lines.push_back(text.substr(0, length));
        text.remove_prefix(length);
    }
    return lines;
}

// toml++ numbers lines from 1; 0 means "not known" (never for parsed nodes).
std::size_t line_of(const toml::source_position& p) {
    return p.line > 0 ? p.line - 1 : 0;
}

// The lines a node and everything under it span.
void extend(const toml::node& node, TableRegion& unit) {
    unit.last = std::max({unit.last, line_of(node.source().begin), line_of(node.source().end)});
    if (const auto* table = node.as_table())
        for (const auto& [key, value] : *table) extend(value, unit);
    if (const auto* array = node.as_array())
        for (const auto& value : *array) extend(value, unit);
}

TableRegion make_unit(std::string key, bool array, std::size_t index, const toml::node& node,
                      const std::vector<std::string_view>& lines) {
    TableRegion unit{.key = std::move(key), .array = array, .index = index};
    if (const auto* table = node.as_table()) {
        if (const auto name = (*table)["name"].value<std::string>()) unit.name = *name;
        unit.separable = !table->is_inline();
    } else {
        unit.separable = false;  // a plain value at the top: nothing to rewrite on its own
    }
    unit.header = line_of(node.source().begin);
    unit.last = unit.header;
    extend(node, unit);
    if (unit.header >= lines.size() || !trimmed(lines[unit.header]).starts_with('['))
        unit.separable = false;
    return unit;
}

}  // namespace

std::string TableLayout::text(const TableRegion& t) const {
    std::string out;
    for (std::size_t i = t.header; i <= t.last && i < lines.size(); ++i) out += lines[i];
    if (!out.empty() && out.back() != '\n') out += '\n';
    return out;
}

models::Expected<TableLayout, models::Diagnostic> table_layout(std::string_view text,
                                                               const std::string& file) {
    TableLayout layout{.lines = split_lines(text), .tables = {}};
    toml::table root;
    try {
        root = toml::parse(text, file);
    } catch (const toml::parse_error& e) {
        return models::unexpected(
            models::Diagnostic{.file = file,
                               .line = static_cast<int>(e.source().begin.line),
                               .column = static_cast<int>(e.source().begin.column),
                               .message = std::string(e.description())});
    }
    for (const auto& [key, value] : root) {
        const std::string name(key.str());
        const auto* array = value.as_array();
        if (array && !array->empty() && array->is_array_of_tables()) {
            for (std::size_t i = 0; i < array->size(); ++i)
                layout.tables.push_back(make_unit(name, true, i, *array->get(i), layout.lines));
        } else {
            layout.tables.push_back(make_unit(name, false, 0, value, layout.lines));
        }
    }
    auto& tables = layout.tables;
    std::sort(tables.begin(), tables.end(),
              [](const TableRegion& a, const TableRegion& b) { return a.header < b.header; });
    // TOML lets a table's sub-tables stand after another table ([a] [b] [a.c]): such a
    // unit has no one region of its own, nor has the one it encloses.
    for (std::size_t i = 0; i + 1 < tables.size(); ++i)
        if (tables[i].last >= tables[i + 1].header)
            tables[i].separable = tables[i + 1].separable = false;
    for (std::size_t i = 0; i < tables.size(); ++i) {
        const std::size_t floor = i == 0 ? 0 : tables[i - 1].last + 1;
        auto& t = tables[i];
        t.comment = t.header;
        while (t.comment > floor && is_comment(layout.lines[t.comment - 1])) --t.comment;
    }
    for (std::size_t i = 0; i < tables.size(); ++i) {
        const std::size_t ceiling =
            i + 1 < tables.size() ? tables[i + 1].comment : layout.lines.size();
        auto& t = tables[i];
        t.tail = t.last;
        while (t.tail + 1 < ceiling && is_comment(layout.lines[t.tail + 1])) ++t.tail;
    }
    return layout;
}

}  // namespace fovea::runtime::detail
