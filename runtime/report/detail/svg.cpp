#include "runtime/report/detail/svg.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace fovea::runtime::report::detail {

std::string escape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

Svg::Svg(int width, int height)
    : body_(fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
                        "viewBox=\"0 0 {0} {1}\">\n",
                        width, height)) {}

void Svg::rect(double x, double y, double w, double h, std::string_view fill,
               std::string_view title) {
    body_ += fmt::format(
        "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" "
        "fill=\"{}\">",
        x, y, w, h, fill);
    if (!title.empty()) body_ += fmt::format("<title>{}</title>", escape(title));
    body_ += "</rect>\n";
}

void Svg::line(double x0, double y0, double x1, double y1, std::string_view stroke, double width,
               bool dashed) {
    body_ += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" "
        "stroke-width=\"{}\"{}/>\n",
        x0, y0, x1, y1, stroke, width, dashed ? " stroke-dasharray=\"4 3\"" : "");
}

void Svg::text(double x, double y, std::string_view text, std::string_view fill, int size,
               Anchor anchor) {
    const char* where = anchor == Anchor::Middle ? " text-anchor=\"middle\""
                        : anchor == Anchor::End  ? " text-anchor=\"end\""
                                                 : "";
    body_ +=
        fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"{}\" font-size=\"{}\"{}>{}</text>\n", x,
                    y, fill, size, where, escape(text));
}

void Svg::polyline(const std::vector<std::pair<double, double>>& points, std::string_view stroke) {
    if (points.empty()) return;
    body_ += "<polyline fill=\"none\" stroke-width=\"1.2\" stroke=\"";
    body_ += stroke;
    body_ += "\" points=\"";
    for (const auto& [x, y] : points) body_ += fmt::format("{:.1f},{:.1f} ", x, y);
    body_ += "\"/>\n";
}

std::vector<std::pair<double, double>> thin_polyline(
    const std::vector<std::pair<double, double>>& points) {
    std::vector<std::pair<double, double>> out;
    std::size_t i = 0;
    while (i < points.size()) {
        const double column = std::floor(points[i].first);
        std::size_t end = i, low = i, high = i;
        while (end < points.size() && std::floor(points[end].first) == column) {
            if (points[end].second < points[low].second) low = end;
            if (points[end].second > points[high].second) high = end;
            ++end;
        }
        std::size_t keep[] = {i, std::min(low, high), std::max(low, high), end - 1};
        for (std::size_t k = 0; k < 4; ++k)
            if (k == 0 || keep[k] != keep[k - 1]) out.push_back(points[keep[k]]);
        i = end;
    }
    return out;
}

}  // namespace fovea::runtime::report::detail
