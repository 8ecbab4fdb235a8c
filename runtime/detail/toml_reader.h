#pragma once
// Reads one TOML table against a schema: typed getters that record which keys were
// used, and finish() that reports every key nobody asked for. All errors go to a
// Diagnostics with the file, line and column of the offending key or value.

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "models/diagnostic.h"
#include "runtime/project.h"

namespace fovea::runtime::detail {

models::Location location_of(const toml::source_region& region, const std::string& file);

class TomlReader {
  public:
    // `what` names the table in messages: "[project]", "[[bus]] 'powertrain'".
    TomlReader(const toml::table& table, std::string what, const std::string& file,
               models::Diagnostics& diagnostics);

    std::optional<std::string> string(std::string_view key, bool required = false);
    std::optional<double> number(std::string_view key, bool required = false);
    std::optional<std::int64_t> integer(std::string_view key, bool required = false);
    std::optional<bool> boolean(std::string_view key);
    // "100ms", "2s" or a number of seconds.
    std::optional<std::int64_t> duration(std::string_view key, bool required = false);
    std::optional<std::vector<std::string>> strings(std::string_view key, bool required = false);
    // A string or an array of strings.
    std::optional<std::vector<std::string>> one_or_more_strings(std::string_view key,
                                                                bool required = false);
    std::optional<std::vector<double>> numbers(std::string_view key, std::size_t count);
    // One of `choices`; the message lists them.
    std::optional<std::string> choice(std::string_view key,
                                      std::initializer_list<std::string_view> choices,
                                      bool required = false);
    // The raw node (marked as used), for values of a shape no getter above reads, such
    // as arrays mixing strings and inline tables.
    const toml::node* node(std::string_view key, bool required = false) {
        return get(key, required);
    }
    // [[key]]: an array of tables (absent: empty).
    std::vector<const toml::table*> tables(std::string_view key);
    const toml::table* table(std::string_view key);

    // Reports unknown keys. Call once, after every getter.
    void finish();

    void error(const toml::node& at, std::string message);
    void error_here(std::string message);  // at the table itself
    models::Location where() const { return location_of(table_.source(), file_); }
    const std::string& what() const { return what_; }
    void rename(std::string what) { what_ = std::move(what); }

  private:
    const toml::node* get(std::string_view key, bool required);
    void type_error(std::string_view key, const toml::node& node, std::string_view expected);

    const toml::table& table_;
    std::string what_;
    const std::string& file_;
    models::Diagnostics& diagnostics_;
    std::set<std::string, std::less<>> used_;
};

}  // namespace fovea::runtime::detail
