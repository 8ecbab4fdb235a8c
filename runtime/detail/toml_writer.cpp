#include "runtime/detail/toml_writer.h"

#include <sstream>
#include <utility>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "models/written_path.h"

namespace fovea::runtime::detail {

TomlValue toml_string(std::string_view s) {
    // Basic strings on one line ("...", escapes for quotes, control characters and line
    // breaks), as people write project files.
    constexpr auto kFlags = toml::toml_formatter::default_flags &
                            ~toml::format_flags::allow_literal_strings &
                            ~toml::format_flags::allow_multi_line_strings;
    std::ostringstream out;
    out << toml::toml_formatter{toml::value<std::string>(std::string(s)), kFlags};
    return {out.str()};
}

// fmt's "{}" is the shortest text that reads back as the same value; TOML spells the
// special values inf and nan.
TomlValue toml_number(double v) {
    return {fmt::format("{}", v)};
}

TomlValue toml_number(float v) {
    return {fmt::format("{}", v)};
}

TomlValue toml_integer(std::int64_t v) {
    return {fmt::format("{}", v)};
}

TomlValue toml_bool(bool v) {
    return {v ? "true" : "false"};
}

TomlValue toml_duration(std::int64_t ns) {
    // The largest unit that divides exactly, so parse_duration() gets back every nanosecond.
    constexpr std::pair<std::int64_t, const char*> kUnits[] = {
        {86'400'000'000'000, "d"}, {3'600'000'000'000, "h"}, {60'000'000'000, "min"},
        {1'000'000'000, "s"},      {1'000'000, "ms"},        {1'000, "us"},
    };
    if (ns == 0) return toml_string("0s");
    for (const auto& [scale, unit] : kUnits)
        if (ns % scale == 0) return toml_string(fmt::format("{}{}", ns / scale, unit));
    return toml_string(fmt::format("{}ns", ns));
}

TomlValue toml_array(const std::vector<TomlValue>& items) {
    std::string text = "[";
    for (std::size_t i = 0; i < items.size(); ++i) {
        if (i > 0) text += ", ";
        text += items[i].text;
    }
    return {text + "]"};
}

TomlValue toml_strings(const std::vector<std::string>& items) {
    std::vector<TomlValue> values;
    values.reserve(items.size());
    for (const auto& s : items) values.push_back(toml_string(s));
    return toml_array(values);
}

namespace {

// Bare keys are A-Za-z0-9_- (TOML 1.0, "Keys"); anything else is quoted.
std::string toml_key(std::string_view key) {
    const bool bare = !key.empty() && key.find_first_not_of(
                                          "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                          "0123456789_-") == std::string_view::npos;
    return bare ? std::string(key) : toml_string(key).text;
}

}  // namespace

TomlInline& TomlInline::set(std::string_view key, TomlValue value) {
    entries_.emplace_back(std::string(key), std::move(value));
    return *this;
}

TomlValue TomlInline::value() const {
    if (entries_.empty()) return {"{}"};
    std::string text = "{ ";
    for (std::size_t i = 0; i < entries_.size(); ++i) {
        if (i > 0) text += ", ";
        text += toml_key(entries_[i].first) + " = " + entries_[i].second.text;
    }
    return {text + " }"};
}

TomlWriter::TomlWriter(std::filesystem::path dir, const ProjectComments* comments)
    : dir_(std::move(dir)), comments_(comments) {
    if (comments_ && !comments_->header.empty()) comment(comments_->header);
}

void TomlWriter::comment(std::string_view text) {
    while (!text.empty()) {
        const auto end = text.find('\n');
        const std::string_view line = text.substr(0, end);
        text_ += line.empty() ? "#\n" : fmt::format("# {}\n", line);
        if (end == std::string_view::npos) break;
        text.remove_prefix(end + 1);
    }
}

void TomlWriter::header(std::string_view name, std::string_view bracketed) {
    if (!text_.empty()) text_ += '\n';
    auto seen = tables_seen_.find(name);
    if (seen == tables_seen_.end()) seen = tables_seen_.emplace(std::string(name), 0).first;
    if (comments_)
        if (const std::string* text = comments_->find(name, seen->second++)) comment(*text);
    text_ += bracketed;
    text_ += '\n';
}

void TomlWriter::table(std::string_view name) {
    header(name, fmt::format("[{}]", name));
}

void TomlWriter::array_table(std::string_view name) {
    header(name, fmt::format("[[{}]]", name));
}

void TomlWriter::set(std::string_view key, TomlValue value) {
    text_ += toml_key(key) + " = " + value.text + '\n';
}

void TomlWriter::set_duration(std::string_view key, std::int64_t ns, std::int64_t fallback) {
    if (ns != fallback) set(key, toml_duration(ns));
}

void TomlWriter::set_number(std::string_view key, double value, double fallback) {
    if (value != fallback) set(key, toml_number(value));
}

void TomlWriter::set_number(std::string_view key, float value, float fallback) {
    if (value != fallback) set(key, toml_number(value));
}

void TomlWriter::set_integer(std::string_view key, std::int64_t value, std::int64_t fallback) {
    if (value != fallback) set(key, toml_integer(value));
}

void TomlWriter::set_bool(std::string_view key, bool value, bool fallback) {
    if (value != fallback) set(key, toml_bool(value));
}

TomlValue TomlWriter::path(const std::filesystem::path& p) const {
    // Relative to the file's folder, as the loader resolves it, so the file moves with its
    // folder; absolute where the loader would refuse the relative form (a path out of the
    // folder in a project that does not allow it, docs/project-file.md "Paths").
    // An absolute path with '.' or '..' in it is written as held: the loader takes an
    // absolute path as written, and normalising it could name another file where a link
    // is on the way ("/a/b/../p" is not "/a/p" when b is a link).
    namespace fs = std::filesystem;
    if (p.is_absolute() && p != p.lexically_normal()) return toml_string(p.generic_string());
    std::error_code ec;
    const fs::path target = fs::absolute(p, ec).lexically_normal();
    const fs::path base = fs::absolute(dir_.empty() ? fs::path(".") : dir_, ec).lexically_normal();
    fs::path relative = target.lexically_relative(base);
    if (ec || relative.empty()) relative = target;
    const models::WrittenPath back = models::resolve_written_path(dir_, relative);
    if (back.escape != models::PathEscape::None && !allow_outside_) relative = target;
    return toml_string(relative.generic_string());
}

}  // namespace fovea::runtime::detail
