#include "models/scene/obj_loader.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <vector>

namespace fovea::models::scene {

namespace {

struct Token {
    std::string_view text;
    int line = 0;
    int column = 0;
};

// Splits the input into statements of whitespace-separated tokens. A statement ends
// at an unescaped newline; `\` before a newline continues it; `#` starts a comment.
// Positions are kept per token so a continued statement still points at the right line.
class Tokenizer {
  public:
    explicit Tokenizer(std::string_view text) : text_(text) {}

    // Fills `out` with the next non-empty statement; false at the end of the input.
    bool next(std::vector<Token>& out) {
        out.clear();
        while (pos_ < text_.size()) {
            const char c = text_[pos_];
            if (c == '\n') {
                advance_line();
                if (!out.empty()) return true;
            } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
                advance();
            } else if (c == '\\' && continues_line()) {
                // Swallow the backslash, an optional \r and the newline.
                advance();
                if (text_[pos_] == '\r') advance();
                advance_line();
            } else if (c == '#') {
                while (pos_ < text_.size() && text_[pos_] != '\n') advance();
            } else {
                out.push_back(read_token());
            }
        }
        return !out.empty();
    }

  private:
    bool continues_line() const {
        std::size_t p = pos_ + 1;
        if (p < text_.size() && text_[p] == '\r') ++p;
        return p < text_.size() && text_[p] == '\n';
    }
    Token read_token() {
        Token t{{}, line_, column_};
        const std::size_t start = pos_;
        while (pos_ < text_.size()) {
            const char c = text_[pos_];
            if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v' ||
                c == '#' || (c == '\\' && continues_line()))
                break;
            advance();
        }
        t.text = text_.substr(start, pos_ - start);
        return t;
    }
    void advance() {
        ++pos_;
        ++column_;
    }
    void advance_line() {
        ++pos_;
        ++line_;
        column_ = 1;
    }

    std::string_view text_;
    std::size_t pos_ = 0;
    int line_ = 1;
    int column_ = 1;
};

bool is_ignored_statement(std::string_view keyword) {
    // Valid OBJ that a wireframe has no use for (texture/normal/parameter vertices,
    // grouping, display attributes, free-form curves and surfaces).
    static constexpr std::array<std::string_view, 31> kIgnored = {
        "vt",        "vn",     "vp",     "g",      "o",        "s",        "mg",   "usemtl",
        "mtllib",    "maplib", "usemap", "bevel",  "c_interp", "d_interp", "lod",  "shadow_obj",
        "trace_obj", "ctech",  "stech",  "cstype", "deg",      "bmat",     "step", "curv",
        "curv2",     "surf",   "parm",   "trim",   "hole",     "scrv",     "sp"};
    for (std::string_view k : kIgnored)
        if (keyword == k) return true;
    return keyword == "end" || keyword == "con";
}

class ObjParser {
  public:
    ObjParser(std::string_view text, const std::string& file) : tokens_(text), file_(file) {}

    Expected<ObjModel, Diagnostics> run() {
        std::vector<Token> statement;
        while (tokens_.next(statement)) parse_statement(statement);
        check_forward_references();
        if (errors_ > kMaxObjErrors)
            diagnostics_.error(file_, 0, 0,
                               std::to_string(errors_ - kMaxObjErrors) + " more errors not shown");
        if (diagnostics_.has_errors()) return unexpected(std::move(diagnostics_));
        model_.stats.duplicate_edges = edges_.finish(model_.mesh);
        model_.stats.degenerate_edges = edges_.degenerate();
        return std::move(model_);
    }

  private:
    void error(const Token& at, std::string message) {
        if (++errors_ <= kMaxObjErrors)
            diagnostics_.error(file_, at.line, at.column, std::move(message));
    }

    void parse_statement(const std::vector<Token>& s) {
        const std::string_view keyword = s.front().text;
        if (keyword == "v")
            parse_vertex(s);
        else if (keyword == "f")
            parse_element(s, 3, true);
        else if (keyword == "l")
            parse_element(s, 2, false);
        else if (keyword == "p")
            ++model_.stats.points;
        else if (is_ignored_statement(keyword))
            ++model_.stats.ignored_statements;
        else
            error(s.front(), "unknown OBJ statement '" + std::string(keyword) + "'");
    }

    // v x y z [w]: w is a rational-curve weight, not a divisor, so it is checked and ignored.
    void parse_vertex(const std::vector<Token>& s) {
        if (s.size() < 4 || s.size() > 5) {
            error(s.front(), "a vertex needs 3 coordinates (v x y z [w]), got " +
                                 std::to_string(s.size() - 1));
            return;
        }
        static constexpr const char* kAxis[] = {"x", "y", "z", "w"};
        std::array<float, 4> xyzw{0, 0, 0, 1};
        for (std::size_t i = 1; i < s.size(); ++i) {
            if (!parse_float(s[i].text, xyzw[i - 1])) {
                error(s[i], std::string("expected a number for the ") + kAxis[i - 1] +
                                " coordinate, got '" + std::string(s[i].text) + "'");
                return;
            }
        }
        if (model_.mesh.vertices.size() == std::numeric_limits<std::uint32_t>::max()) {
            error(s.front(), "too many vertices (at most 4294967295)");
            return;
        }
        model_.mesh.vertices.emplace_back(xyzw[0], xyzw[1], xyzw[2]);
    }

    // f v1 v2 v3 ... (closed polygon) or l v1 v2 ... (open polyline); each reference is
    // v, v/vt, v/vt/vn or v//vn, and only v matters here.
    void parse_element(const std::vector<Token>& s, std::size_t min_refs, bool closed) {
        const char* what = closed ? "a face" : "a line";
        if (s.size() - 1 < min_refs) {
            error(s.front(), std::string(what) + " needs at least " + std::to_string(min_refs) +
                                 " vertices, got " + std::to_string(s.size() - 1));
            return;
        }
        refs_.clear();
        for (std::size_t i = 1; i < s.size(); ++i) {
            std::uint32_t v = 0;
            if (!parse_reference(s[i], closed ? 3 : 2, v)) return;
            refs_.push_back(v);
        }
        for (std::size_t i = 0; i + 1 < refs_.size(); ++i) edges_.add(refs_[i], refs_[i + 1]);
        if (closed) {
            edges_.add(refs_.back(), refs_.front());
            for (std::size_t i = 1; i + 1 < refs_.size(); ++i)
                model_.triangles.push_back({refs_[0], refs_[i], refs_[i + 1]});
        }
        ++(closed ? model_.stats.faces : model_.stats.polylines);
    }

    bool parse_reference(const Token& t, int max_parts, std::uint32_t& out) {
        const std::string_view text = t.text;
        int parts = 1;
        for (char c : text) parts += c == '/';
        const std::string_view first = text.substr(0, text.find('/'));
        if (parts > max_parts || !valid_index_parts(text.substr(first.size()))) {
            error(t, "malformed vertex reference '" + std::string(text) + "' (expected " +
                         (max_parts == 3 ? "v, v/vt, v/vt/vn or v//vn" : "v or v/vt") + ")");
            return false;
        }
        std::int64_t index = 0;
        const auto [end, ec] = std::from_chars(first.data(), first.data() + first.size(), index);
        if (first.empty() || ec != std::errc() || end != first.data() + first.size()) {
            error(t, "expected a vertex index, got '" + std::string(text) + "'");
            return false;
        }
        const auto defined = static_cast<std::int64_t>(model_.mesh.vertices.size());
        if (index == 0) {
            error(t,
                  "vertex index 0 is invalid (OBJ indices start at 1; negative ones count back)");
            return false;
        }
        if (index < 0) {
            if (-index > defined) {
                error(t, "relative vertex index " + std::to_string(index) +
                             " reaches before the first vertex (" + std::to_string(defined) +
                             " defined so far)");
                return false;
            }
            out = static_cast<std::uint32_t>(defined + index);
            return true;
        }
        if (index > std::numeric_limits<std::uint32_t>::max()) {
            error(t, "vertex index " + std::to_string(index) + " is too large");
            return false;
        }
        out = static_cast<std::uint32_t>(index - 1);
        // A vertex may be defined after the element that uses it; checked at the end.
        if (index > defined) pending_.push_back({t, index});
        return true;
    }

    // The "/vt/vn" tail after the vertex index: each part empty or an integer.
    static bool valid_index_parts(std::string_view tail) {
        while (!tail.empty()) {
            tail.remove_prefix(1);  // the '/'
            const std::string_view part = tail.substr(0, tail.find('/'));
            if (!part.empty()) {
                std::int64_t ignored = 0;
                const auto [end, ec] =
                    std::from_chars(part.data(), part.data() + part.size(), ignored);
                if (ec != std::errc() || end != part.data() + part.size() || ignored == 0)
                    return false;
            }
            tail.remove_prefix(part.size());
        }
        return true;
    }

    void check_forward_references() {
        const auto defined = static_cast<std::int64_t>(model_.mesh.vertices.size());
        for (const auto& [token, index] : pending_)
            if (index > defined)
                error(token, "vertex index " + std::to_string(index) +
                                 " is out of range (the file defines " + std::to_string(defined) +
                                 " vertices)");
    }

    static bool parse_float(std::string_view text, float& out) {
        if (!text.empty() && text.front() == '+') text.remove_prefix(1);  // from_chars refuses '+'
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
        return !text.empty() && ec == std::errc() && end == text.data() + text.size() &&
               std::isfinite(out);
    }

    struct Pending {
        Token token;
        std::int64_t index;
    };

    Tokenizer tokens_;
    const std::string& file_;
    Diagnostics diagnostics_;
    std::size_t errors_ = 0;
    ObjModel model_;
    EdgeBuilder edges_;
    std::vector<std::uint32_t> refs_;
    std::vector<Pending> pending_;
};

}  // namespace

Expected<ObjModel, Diagnostics> parse_obj(std::string_view text, const std::string& file) {
    return ObjParser(text, file).run();
}

Expected<ObjModel, Diagnostics> load_obj(const std::filesystem::path& path) {
    // A folder opens as a stream on Linux, and reading it throws (EISDIR).
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        Diagnostics d;
        d.error(path.string(), 0, 0, "is a folder, not a 3D model file");
        return unexpected(std::move(d));
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        Diagnostics d;
        d.error(path.string(), 0, 0,
                std::filesystem::exists(path) ? "cannot read the 3D model" : "no such file");
        return unexpected(std::move(d));
    }
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) {
        Diagnostics d;
        d.error(path.string(), 0, 0, "read error while loading the 3D model");
        return unexpected(std::move(d));
    }
    return parse_obj(text, path.string());
}

}  // namespace fovea::models::scene
