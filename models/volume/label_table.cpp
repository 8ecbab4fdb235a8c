// Label tables: the niivue JSON form ({"R": [...], "G": [...], "B": [...], "A": [...],
// "I": [...], "labels": [...]}, parallel arrays, colours 0..255) and Caret XML
// (<Label Key="1" Red="0.0" Green="1.0" Blue="0.0" Alpha="1"><![CDATA[spleen]]></Label>,
// colours 0..1), plus the dispatch of load_volume().

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <variant>

#include "models/volume/detail/raw_io.h"
#include "models/volume/volume_io.h"

namespace fovea::models::volume {

namespace {

// Just enough JSON (RFC 8259) for a label table: the top-level object's arrays of
// numbers or strings; other values are parsed and ignored. Errors give line:column.
class JsonArrays {
  public:
    JsonArrays(std::string_view text, std::string name) : s_(text), name_(std::move(name)) {}

    std::optional<Diagnostic> parse() {
        skip_ws();
        if (!eat('{')) return error("a label table must be a JSON object");
        skip_ws();
        if (eat('}')) return std::nullopt;
        for (;;) {
            skip_ws();
            std::string key;
            if (!string(key)) return error("expected a quoted key");
            skip_ws();
            if (!eat(':')) return error("expected ':' after a key");
            skip_ws();
            if (peek() == '[') {
                if (auto e = array(arrays_[key])) return e;
            } else if (auto e = skip_value()) {
                return e;
            }
            skip_ws();
            if (eat(',')) continue;
            if (eat('}')) return std::nullopt;
            return error("expected ',' or '}'");
        }
    }
    using Item = std::variant<double, std::string>;
    const std::vector<Item>* get(const std::string& key) const {
        const auto it = arrays_.find(key);
        return it == arrays_.end() ? nullptr : &it->second;
    }
    Diagnostic error_at_start(std::string message) const {
        return {Diagnostic::Level::Error, name_, 1, 1, message};
    }

  private:
    char peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }
    bool eat(char c) {
        if (peek() != c) return false;
        ++pos_;
        return true;
    }
    void skip_ws() {
        while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    }
    Diagnostic error(std::string message) const {
        int line = 1, col = 1;
        for (std::size_t i = 0; i < pos_ && i < s_.size(); ++i) {
            if (s_[i] == '\n')
                ++line, col = 1;
            else
                ++col;
        }
        return {Diagnostic::Level::Error, name_, line, col, std::move(message)};
    }
    bool string(std::string& out) {
        if (!eat('"')) return false;
        while (pos_ < s_.size() && s_[pos_] != '"') {
            if (s_[pos_] == '\\' && pos_ + 1 < s_.size()) {
                const char e = s_[++pos_];
                out += e == 'n'   ? '\n'
                       : e == 't' ? '\t'
                                  : e;  // \uXXXX kept verbatim: names are ASCII
            } else {
                out += s_[pos_];
            }
            ++pos_;
        }
        return eat('"');
    }
    std::optional<Diagnostic> value(std::optional<Item>& out) {
        if (peek() == '"') {
            std::string str;
            if (!string(str)) return error("unterminated string");
            out = std::move(str);
            return std::nullopt;
        }
        for (std::string_view word : {"true", "false", "null"})
            if (s_.substr(pos_, word.size()) == word) {
                pos_ += word.size();
                return std::nullopt;
            }
        double x = 0;
        const auto r = std::from_chars(s_.data() + pos_, s_.data() + s_.size(), x);
        if (r.ec != std::errc()) return error("expected a number, a string, true, false or null");
        pos_ = static_cast<std::size_t>(r.ptr - s_.data());
        out = x;
        return std::nullopt;
    }
    std::optional<Diagnostic> array(std::vector<Item>& out) {
        eat('[');
        skip_ws();
        if (eat(']')) return std::nullopt;
        for (;;) {
            skip_ws();
            std::optional<Item> item;
            if (peek() == '[' || peek() == '{') {
                if (auto e = skip_value()) return e;
            } else if (auto e = value(item)) {
                return e;
            }
            if (item) out.push_back(std::move(*item));
            skip_ws();
            if (eat(',')) continue;
            if (eat(']')) return std::nullopt;
            return error("expected ',' or ']' in an array");
        }
    }
    std::optional<Diagnostic> skip_value() {
        if (peek() == '[') {
            std::vector<Item> ignored;
            return array(ignored);
        }
        if (peek() == '{') {
            int depth = 0;
            bool in_string = false;
            for (; pos_ < s_.size(); ++pos_) {
                const char c = s_[pos_];
                if (in_string) {
                    if (c == '\\')
                        ++pos_;
                    else if (c == '"')
                        in_string = false;
                } else if (c == '"') {
                    in_string = true;
                } else if (c == '{') {
                    ++depth;
                } else if (c == '}' && --depth == 0) {
                    ++pos_;
                    return std::nullopt;
                }
            }
            return error("unterminated object");
        }
        std::optional<Item> ignored;
        return value(ignored);
    }

    std::string_view s_;
    std::string name_;
    std::size_t pos_ = 0;
    std::map<std::string, std::vector<Item>> arrays_;
};

std::uint8_t channel(double v) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

std::optional<double> xml_attribute(std::string_view tag, std::string_view attr) {
    const std::string key = std::string(" ") + std::string(attr) + "=\"";
    const auto at = tag.find(key);
    if (at == std::string_view::npos) return std::nullopt;
    const char* p = tag.data() + at + key.size();
    double x = 0;
    const auto r = std::from_chars(p, tag.data() + tag.size(), x);
    if (r.ec != std::errc()) return std::nullopt;
    return x;
}

}  // namespace

Expected<LabelTable, Diagnostic> parse_label_json(std::string_view text, const std::string& name) {
    JsonArrays json(text, name);
    if (auto e = json.parse()) return unexpected(std::move(*e));
    const auto* values = json.get("I");
    const auto* names = json.get("labels");
    if (!values || !names)
        return unexpected(json.error_at_start(
            "a label table needs the arrays \"I\" (label values) and \"labels\""));
    if (values->size() != names->size())
        return unexpected(json.error_at_start(detail::str(
            "\"I\" has ", values->size(), " entries but \"labels\" has ", names->size())));
    const std::vector<JsonArrays::Item>* rgba[4] = {json.get("R"), json.get("G"), json.get("B"),
                                                    json.get("A")};
    LabelTable table;
    for (std::size_t i = 0; i < values->size(); ++i) {
        const auto* v = std::get_if<double>(&(*values)[i]);
        const auto* n = std::get_if<std::string>(&(*names)[i]);
        if (!v || !n)
            return unexpected(json.error_at_start(detail::str("entry ", i,
                                                              " of \"I\"/\"labels\" must be a "
                                                              "number and a string")));
        Label l;
        l.value = static_cast<int>(std::lround(*v));
        l.name = *n;
        for (int c = 0; c < 4; ++c)
            if (rgba[c] && i < rgba[c]->size())
                if (const auto* x = std::get_if<double>(&(*rgba[c])[i]))
                    l.rgba[static_cast<std::size_t>(c)] = channel(*x);
        table.add(std::move(l));
    }
    return table;
}

Expected<LabelTable, Diagnostic> parse_caret_labels(std::string_view xml, const std::string& name) {
    LabelTable table;
    std::size_t at = 0;
    while ((at = xml.find("<Label ", at)) != std::string_view::npos) {
        const auto tag_end = xml.find('>', at);
        const auto close = xml.find("</Label>", at);
        if (tag_end == std::string_view::npos || close == std::string_view::npos || close < tag_end)
            return unexpected(
                detail::located(name, 0,
                                detail::str("Caret label table: <Label> at character ", at,
                                            " of the extension is not closed")));
        const std::string_view tag = xml.substr(at, tag_end - at);
        std::string_view text = xml.substr(tag_end + 1, close - tag_end - 1);
        if (text.starts_with("<![CDATA[") && text.ends_with("]]>"))
            text = text.substr(9, text.size() - 12);
        const auto key = xml_attribute(tag, "Key");
        if (!key)
            return unexpected(detail::located(
                name, 0,
                detail::str("Caret label table: <Label> at character ", at, " has no Key")));
        Label l;
        l.value = static_cast<int>(std::lround(*key));
        l.name = std::string(text);
        const char* attrs[4] = {"Red", "Green", "Blue", "Alpha"};
        for (int c = 0; c < 4; ++c)
            if (auto x = xml_attribute(tag, attrs[c]))
                l.rgba[static_cast<std::size_t>(c)] = channel(*x * 255.0);
        table.add(std::move(l));
        at = close;
    }
    return table;
}

Expected<LabelTable, Diagnostic> load_label_table(const std::filesystem::path& file) {
    std::vector<std::uint8_t> bytes;
    std::string why;
    if (!detail::read_file(file, bytes, why))
        return unexpected(detail::located(file.string(), 0, why));
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    if (text.find("<LabelTable") != std::string_view::npos)
        return parse_caret_labels(text, file.string());
    return parse_label_json(text, file.string());
}

std::optional<std::filesystem::path> label_table_beside(const std::filesystem::path& volume) {
    std::string stem = volume.filename().string();
    for (std::string_view ext : {".nii.gz", ".nrrd", ".nhdr", ".nii", ".mhd", ".mha", ".vtk"})
        if (stem.ends_with(ext)) {
            stem.resize(stem.size() - ext.size());
            break;
        }
    auto candidate = volume.parent_path() / (stem + ".json");
    if (std::filesystem::exists(candidate)) return candidate;
    return std::nullopt;
}

Expected<LoadedVolume, Diagnostic> load_volume(const std::filesystem::path& file) {
    const std::string name = file.string();
    std::vector<std::uint8_t> bytes;
    std::string why;
    if (!detail::read_file(file, bytes, why)) return unexpected(detail::located(name, 0, why));
    std::string lower = file.filename().string();
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    const auto dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
    if (lower.ends_with(".nii") || lower.ends_with(".nii.gz")) {
        if (detail::is_gzip(bytes)) {
            std::vector<std::uint8_t> inflated;
            if (!detail::inflate_all(bytes, inflated, why))
                return unexpected(detail::located(name, 0, "gzip: " + why));
            return parse_nifti(inflated, name);
        }
        return parse_nifti(bytes, name);
    }
    if (lower.ends_with(".nrrd") || lower.ends_with(".nhdr")) return parse_nrrd(bytes, name, dir);
    if (lower.ends_with(".mhd") || lower.ends_with(".mha"))
        return parse_metaimage(bytes, name, dir);
    if (lower.ends_with(".vtk")) return parse_vtk_legacy(bytes, name);
    return unexpected(detail::located(
        name, 0,
        "unknown volume format: expected .nii, .nii.gz, .nrrd, .nhdr, .mhd, .mha or .vtk"));
}

}  // namespace fovea::models::volume
