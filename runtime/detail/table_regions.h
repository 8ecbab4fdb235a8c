#pragma once
// Where each table of a TOML text stands, by line, from the source positions toml++
// reports: the unit that saving in place (project_edit.h) keeps byte for byte or
// rewrites. A unit is one top-level table ([project]) or one element of a top-level
// array of tables ([[group]] number 3), together with the sub-tables written under it
// ([[volume.object]] belongs to [volume]). Plain data over the text it was made from.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "models/diagnostic.h"
#include "models/expected.h"

namespace fovea::runtime::detail {

struct TableRegion {
    std::string key;                  // the top-level key: "group", "project"
    bool array = false;               // an element of an array of tables ([[key]])
    std::size_t index = 0;            // its number among the tables of `key`, in file order
    std::optional<std::string> name;  // its 'name' string, if it has one
    // Lines, 0-based, inclusive: the comment block directly above the header (no blank
    // line between; == header when there is none), the header, the last line holding any
    // of its keys or sub-table headers, and `tail`: `last` plus the comment lines that
    // follow it without a blank line, up to the next table's comment block.
    std::size_t comment = 0;
    std::size_t header = 0;
    std::size_t last = 0;
    std::size_t tail = 0;
    // False when the unit cannot be rewritten on its own: written as an inline table or
    // dotted keys instead of under a [header], or split by another table's header.
    bool separable = true;
};

struct TableLayout {
    std::vector<std::string_view> lines;  // every line with its line ending
    std::vector<TableRegion> tables;      // in file order (by header line)

    // Lines header..last of `t`, joined: the table as written, without the comments
    // around it.
    std::string text(const TableRegion& t) const;
};

// The layout of `text` (which must outlive it); a parse error is located in `file`.
models::Expected<TableLayout, models::Diagnostic> table_layout(std::string_view text,
                                                               const std::string& file);

}  // namespace fovea::runtime::detail
