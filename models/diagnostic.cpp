#include "models/diagnostic.h"

#include <algorithm>

namespace fovea::models {

std::string Diagnostic::str() const {
    std::string out;
    if (!file.empty()) {
        out += file;
        if (offset >= 0) {
            out += ':' + std::to_string(offset);
        } else if (line > 0) {
            out += ':' + std::to_string(line);
            if (column > 0) out += ':' + std::to_string(column);
        }
        out += ": ";
    }
    out += level == Level::Error ? "error: " : "warning: ";
    out += message;
    return out;
}

void Diagnostics::error(std::string file, int line, int column, std::string message) {
    items_.push_back({Diagnostic::Level::Error, std::move(file), line, column, std::move(message)});
}

void Diagnostics::warning(std::string file, int line, int column, std::string message) {
    items_.push_back(
        {Diagnostic::Level::Warning, std::move(file), line, column, std::move(message)});
}

void Diagnostics::error_at_offset(std::string file, std::int64_t offset, std::string message) {
    Diagnostic d{Diagnostic::Level::Error, std::move(file), 0, 0, std::move(message)};
    d.offset = offset;
    items_.push_back(std::move(d));
}

void Diagnostics::warning_at_offset(std::string file, std::int64_t offset, std::string message) {
    Diagnostic d{Diagnostic::Level::Warning, std::move(file), 0, 0, std::move(message)};
    d.offset = offset;
    items_.push_back(std::move(d));
}

void Diagnostics::append(const Diagnostics& other) {
    items_.insert(items_.end(), other.items_.begin(), other.items_.end());
}

bool Diagnostics::has_errors() const {
    return error_count() > 0;
}

std::size_t Diagnostics::error_count() const {
    return static_cast<std::size_t>(std::count_if(items_.begin(), items_.end(), [](const auto& d) {
        return d.level == Diagnostic::Level::Error;
    }));
}

std::string Diagnostics::str() const {
    std::string out;
    for (const auto& d : items_) out += d.str() + '\n';
    return out;
}

}  // namespace fovea::models
