#include "runtime/detail/toml_reader.h"

#include <fmt/format.h>

#include "runtime/duration.h"

namespace fovea::runtime::detail {

namespace {

std::string_view type_name(const toml::node& node) {
    switch (node.type()) {
        case toml::node_type::string:
            return "a string";
        case toml::node_type::integer:
            return "an integer";
        case toml::node_type::floating_point:
            return "a floating-point number";
        case toml::node_type::boolean:
            return "a boolean";
        case toml::node_type::array:
            return "an array";
        case toml::node_type::table:
            return "a table";
        case toml::node_type::date:
            return "a date";
        case toml::node_type::time:
            return "a time";
        case toml::node_type::date_time:
            return "a date-time";
        case toml::node_type::none:
            break;
    }
    return "nothing";
}

}  // namespace

models::Location location_of(const toml::source_region& region, const std::string& file) {
    return {file, static_cast<int>(region.begin.line), static_cast<int>(region.begin.column)};
}

TomlReader::TomlReader(const toml::table& table, std::string what, const std::string& file,
                       models::Diagnostics& diagnostics)
    : table_(table), what_(std::move(what)), file_(file), diagnostics_(diagnostics) {}

void TomlReader::error(const toml::node& at, std::string message) {
    const models::Location l = location_of(at.source(), file_);
    diagnostics_.error(l.file, l.line, l.column, std::move(message));
}

void TomlReader::error_here(std::string message) {
    const models::Location l = where();
    diagnostics_.error(l.file, l.line, l.column, std::move(message));
}

const toml::node* TomlReader::get(std::string_view key, bool required) {
    used_.emplace(key);
    const toml::node* node = table_.get(key);
    if (!node && required) error_here(fmt::format("{} needs '{}'", what_, key));
    return node;
}

void TomlReader::type_error(std::string_view key, const toml::node& node,
                            std::string_view expected) {
    error(node,
          fmt::format("'{}' in {} must be {}, not {}", key, what_, expected, type_name(node)));
}

std::optional<std::string> TomlReader::string(std::string_view key, bool required) {
    const toml::node* node = get(key, required);
    if (!node) return std::nullopt;
    if (const auto* s = node->as_string()) return s->get();
    type_error(key, *node, "a string");
    return std::nullopt;
}

std::optional<double> TomlReader::number(std::string_view key, bool required) {
    const toml::node* node = get(key, required);
    if (!node) return std::nullopt;
    if (const auto* f = node->as_floating_point()) return f->get();
    if (const auto* i = node->as_integer()) return static_cast<double>(i->get());
    type_error(key, *node, "a number");
    return std::nullopt;
}

std::optional<std::int64_t> TomlReader::integer(std::string_view key, bool required) {
    const toml::node* node = get(key, required);
    if (!node) return std::nullopt;
    if (const auto* i = node->as_integer()) return i->get();
    type_error(key, *node, "an integer");
    return std::nullopt;
}

std::optional<bool> TomlReader::boolean(std::string_view key) {
    const toml::node* node = get(key, false);
    if (!node) return std::nullopt;
    if (const auto* b = node->as_boolean()) return b->get();
    type_error(key, *node, "true or false");
    return std::nullopt;
}

std::optional<std::int64_t> TomlReader::duration(std::string_view key, bool required) {
    const toml::node* node = get(key, required);
    if (!node) return std::nullopt;
    std::optional<std::int64_t> ns;
    if (const auto* s = node->as_string()) {
        ns = parse_duration(s->get());
    } else if (node->is_number()) {
        const double seconds = node->value<double>().value_or(-1);
        if (seconds >= 0) ns = static_cast<std::int64_t>(seconds * 1e9 + 0.5);
    } else {
        type_error(key, *node, "a duration such as \"100ms\" or a number of seconds");
        return std::nullopt;
    }
    if (!ns)
        error(*node, fmt::format("'{}' in {} is not a duration; write it like \"250ms\", \"1.5s\", "
                                 "\"2min\" or a number of seconds",
                                 key, what_));
    return ns;
}

std::optional<std::vector<std::string>> TomlReader::strings(std::string_view key, bool required) {
    const toml::node* node = get(key, required);
    if (!node) return std::nullopt;
    const auto* array = node->as_array();
    if (!array) {
        type_error(key, *node, "an array of strings");
        return std::nullopt;
    }
    std::vector<std::string> out;
    bool ok = true;
    for (const toml::node& item : *array) {
        if (const auto* s = item.as_string()) {
            out.push_back(s->get());
        } else {
            error(item, fmt::format("'{}' in {} must hold only strings, not {}", key, what_,
                                    type_name(item)));
            ok = false;
        }
    }
    if (!ok) return std::nullopt;
    return out;
}

std::optional<std::vector<std::string>> TomlReader::one_or_more_strings(std::string_view key,
                                                                        bool required) {
    const toml::node* node = table_.get(key);
    if (node && node->is_string()) return std::vector<std::string>{*string(key)};
    return strings(key, required);
}

std::optional<std::vector<double>> TomlReader::numbers(std::string_view key, std::size_t count) {
    const toml::node* node = get(key, false);
    if (!node) return std::nullopt;
    const auto* array = node->as_array();
    if (!array || array->size() != count) {
        error(*node, fmt::format("'{}' in {} must be an array of {} numbers", key, what_, count));
        return std::nullopt;
    }
    std::vector<double> out;
    for (const toml::node& item : *array) {
        if (!item.is_number()) {
            error(item, fmt::format("'{}' in {} must hold only numbers, not {}", key, what_,
                                    type_name(item)));
            return std::nullopt;
        }
        out.push_back(item.value<double>().value_or(0.0));
    }
    return out;
}

std::optional<std::string> TomlReader::choice(std::string_view key,
                                              std::initializer_list<std::string_view> choices,
                                              bool required) {
    auto value = string(key, required);
    if (!value) return std::nullopt;
    for (std::string_view c : choices)
        if (*value == c) return value;
    error(*table_.get(key), fmt::format("'{}' in {} must be one of {}, not \"{}\"", key, what_,
                                        fmt::join(choices, ", "), *value));
    return std::nullopt;
}

std::vector<const toml::table*> TomlReader::tables(std::string_view key) {
    const toml::node* node = get(key, false);
    std::vector<const toml::table*> out;
    if (!node) return out;
    const auto* array = node->as_array();
    if (!array || !array->is_array_of_tables()) {
        error(*node, fmt::format("'{}' must be written as one or more [[{}]] tables", key, key));
        return out;
    }
    for (const toml::node& item : *array) out.push_back(item.as_table());
    return out;
}

const toml::table* TomlReader::table(std::string_view key) {
    const toml::node* node = get(key, false);
    if (!node) return nullptr;
    if (const auto* t = node->as_table()) return t;
    error(*node, fmt::format("'{}' must be a table, written [{}]", key, key));
    return nullptr;
}

void TomlReader::finish() {
    for (auto&& [key, node] : table_) {
        if (used_.contains(key.str())) continue;
        std::vector<std::string_view> known(used_.begin(), used_.end());
        const models::Location l = location_of(key.source(), file_);
        diagnostics_.error(l.file, l.line, l.column,
                           fmt::format("unknown key '{}' in {} (known keys: {})", key.str(), what_,
                                       fmt::join(known, ", ")));
    }
}

}  // namespace fovea::runtime::detail
