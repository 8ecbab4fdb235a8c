#pragma once
// What a written project file explains in comments (project_writer.h): a header at the
// top and one comment above any table, found by the table's name and its number among
// the tables of that name ([[group]] number 3 is {"group", 3}; [project] is
// {"project", 0}). `fovea new` says where each part of the file came from this way. A
// loaded file's own comments are not part of its Project; editing a file people wrote
// goes through its text (docs/architecture.md, "Project files").
// Plain data: any thread.

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <utility>

namespace fovea::runtime {

struct ProjectComments {
    std::string header;  // above everything; may hold several lines

    // Replaces the comment above table `name` number `index` (0-based).
    void set(std::string_view name, std::size_t index, std::string text) {
        tables_[{std::string(name), index}] = std::move(text);
    }
    // The comment above that table, or null.
    const std::string* find(std::string_view name, std::size_t index) const {
        const auto it = tables_.find({std::string(name), index});
        return it == tables_.end() ? nullptr : &it->second;
    }
    bool empty() const { return header.empty() && tables_.empty(); }

  private:
    std::map<std::pair<std::string, std::size_t>, std::string> tables_;
};

}  // namespace fovea::runtime
