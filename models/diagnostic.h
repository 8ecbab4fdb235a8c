#pragma once
// A located message about user input (a project file, a DBC, a log line).

#include <cstdint>
#include <string>
#include <vector>

#include "models/location.h"

namespace fovea::models {

struct Diagnostic {
    enum class Level { Error, Warning };

    Level level = Level::Error;
    std::string file;  // empty when the input has no file (command line, stdin)
    int line = 0;      // 1-based; 0 when unknown
    int column = 0;    // 1-based; 0 when unknown
    std::string message;
    // Byte offset in a binary input (BLF, MDF4), which has no lines; -1 when not set.
    std::int64_t offset = -1;

    // "file:line:col: error: message", the form compilers and editors understand, or
    // "file:offset: error: message" for a binary input.
    std::string str() const;
};

// Every problem found in one input, in the order found. Loaders keep going after an
// error so that the user sees all of them at once.
class Diagnostics {
  public:
    void error(std::string file, int line, int column, std::string message);
    void warning(std::string file, int line, int column, std::string message);
    void error(const Location& at, std::string message) {
        error(at.file, at.line, at.column, std::move(message));
    }
    void warning(const Location& at, std::string message) {
        warning(at.file, at.line, at.column, std::move(message));
    }
    // At a byte offset of a binary input.
    void error_at_offset(std::string file, std::int64_t offset, std::string message);
    void warning_at_offset(std::string file, std::int64_t offset, std::string message);
    void add(Diagnostic d) { items_.push_back(std::move(d)); }
    void append(const Diagnostics& other);

    bool has_errors() const;
    std::size_t error_count() const;
    const std::vector<Diagnostic>& items() const { return items_; }
    bool empty() const { return items_.empty(); }
    // All diagnostics, one per line.
    std::string str() const;

  private:
    std::vector<Diagnostic> items_;
};

}  // namespace fovea::models
