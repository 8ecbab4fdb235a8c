#pragma once
// Writes a TOML document as people lay one out: tables in the order they are opened,
// keys in the order they are set, a blank line before each table. Values are formatted
// so that TomlReader reads back exactly what was written: strings through toml++ (its
// escaping), numbers in their shortest round-trip form, durations in the largest unit
// that is exact, paths relative to the folder the file will live in.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/project_comments.h"

namespace fovea::runtime::detail {

// One value, already written as TOML text.
struct TomlValue {
    std::string text;
};

TomlValue toml_string(std::string_view s);
TomlValue toml_number(double v);  // shortest form that reads back as the same double
TomlValue toml_number(float v);   // shortest form that reads back as the same float
TomlValue toml_integer(std::int64_t v);
TomlValue toml_bool(bool v);
TomlValue toml_duration(std::int64_t ns);  // "150ms", "8h", "0s"
TomlValue toml_array(const std::vector<TomlValue>& items);
TomlValue toml_strings(const std::vector<std::string>& items);

// { key = value, ... }: an inline table, keys in the order given.
class TomlInline {
  public:
    TomlInline& set(std::string_view key, TomlValue value);
    bool empty() const { return entries_.empty(); }
    TomlValue value() const;

  private:
    std::vector<std::pair<std::string, TomlValue>> entries_;
};

class TomlWriter {
  public:
    // `dir`: the folder the document will be saved in; paths are written relative to it.
    // `comments` (may be null; must outlive the writer): its header starts the document,
    // and each table gets its comment above its header.
    explicit TomlWriter(std::filesystem::path dir, const ProjectComments* comments = nullptr);

    void comment(std::string_view text);      // "# text" lines, one per line of `text`
    void table(std::string_view name);        // [name]
    void array_table(std::string_view name);  // [[name]]
    void set(std::string_view key, TomlValue value);
    // The same, left out when the value is `fallback` (what the loader assumes without it).
    void set_duration(std::string_view key, std::int64_t ns, std::int64_t fallback);
    void set_number(std::string_view key, double value, double fallback);
    void set_number(std::string_view key, float value, float fallback);
    void set_integer(std::string_view key, std::int64_t value, std::int64_t fallback);
    void set_bool(std::string_view key, bool value, bool fallback);
    // `p` relative to the folder when the loader would take it back so (the path rule of
    // models/written_path.h, with `allow_outside` as the project's), else absolute.
    TomlValue path(const std::filesystem::path& p) const;
    void allow_outside(bool allow) { allow_outside_ = allow; }

    const std::string& text() const { return text_; }

  private:
    void header(std::string_view name, std::string_view bracketed);

    std::filesystem::path dir_;
    const ProjectComments* comments_;
    bool allow_outside_ = false;
    std::map<std::string, std::size_t, std::less<>> tables_seen_;  // by name, for comments_
    std::string text_;
};

}  // namespace fovea::runtime::detail
