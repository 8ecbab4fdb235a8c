#include "layouts/layout_json.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <vector>

namespace fovea::layouts {

namespace {

void number(std::ostream& out, float v) {
    if (!std::isfinite(v)) {
        out << "null";
        return;
    }
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
    out.write(buf, r.ptr - buf);
}

// RFC 8259 section 7: quote, backslash and control characters are escaped; the rest
// (UTF-8 included) is written as it is.
void string(std::ostream& out, std::string_view s) {
    static constexpr char kHex[] = "0123456789abcdef";
    out << '"';
    for (char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '"' || c == '\\') {
            out << '\\' << c;
        } else if (c == '\n') {
            out << "\\n";
        } else if (c == '\t') {
            out << "\\t";
        } else if (c == '\r') {
            out << "\\r";
        } else if (u < 0x20) {
            out << "\\u00" << kHex[u >> 4] << kHex[u & 15];
        } else {
            out << c;
        }
    }
    out << '"';
}

}  // namespace

void write_layout_json(std::ostream& out, glm::vec2 size, std::span<const LayoutEntry> entries) {
    out << "{\"size\": [";
    number(out, size.x);
    out << ", ";
    number(out, size.y);
    out << "], \"instruments\": [";
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const LayoutEntry& e = entries[i];
        out << (i ? ",\n  " : "\n  ") << "{\"group\": ";
        string(out, e.group);
        out << ", \"level\": " << e.level << ", \"doi\": ";
        number(out, e.doi);
        out << ", \"rect\": [";
        const float rect[4] = {e.rect.x, e.rect.y, e.rect.w, e.rect.h};
        for (int k = 0; k < 4; ++k) {
            if (k) out << ", ";
            number(out, rect[k]);
        }
        out << "], \"anchor\": ";
        if (e.has_anchor) {
            out << '[';
            number(out, e.anchor.x);
            out << ", ";
            number(out, e.anchor.y);
            out << ']';
        } else {
            out << "null";
        }
        out << '}';
    }
    out << (entries.empty() ? "]}\n" : "\n]}\n");
}

std::string layout_json(glm::vec2 size, std::span<const LayoutEntry> entries) {
    std::ostringstream out;
    write_layout_json(out, size, entries);
    return out.str();
}

std::string layout_json(const BoardFrame& frame, std::span<const BoardGroup> groups) {
    std::vector<LayoutEntry> entries;
    entries.reserve(frame.instruments.size());
    for (std::size_t g = 0; g < frame.instruments.size() && g < groups.size(); ++g) {
        const PlacedInstrument& p = frame.instruments[g];
        entries.push_back({groups[g].name, p.level, p.doi, p.rect, p.anchored, p.anchor.pixel});
    }
    return layout_json(frame.size, entries);
}

}  // namespace fovea::layouts
