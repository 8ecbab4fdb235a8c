#pragma once
// The few SVG elements the HTML report draws (private to runtime/report): rectangles
// with a tooltip, lines, text and polylines, written as text with one decimal.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fovea::runtime::report::detail {

// Text safe inside HTML and SVG elements and attributes.
std::string escape(std::string_view text);

enum class Anchor { Start, Middle, End };  // where a text's x is

class Svg {
  public:
    Svg(int width, int height);
    void rect(double x, double y, double w, double h, std::string_view fill,
              std::string_view title = {});
    void line(double x0, double y0, double x1, double y1, std::string_view stroke, double width,
              bool dashed = false);
    void text(double x, double y, std::string_view text, std::string_view fill, int size,
              Anchor anchor = Anchor::Start);
    void polyline(const std::vector<std::pair<double, double>>& points, std::string_view stroke);
    std::string str() const { return body_ + "</svg>\n"; }

  private:
    std::string body_;
};

// The points of a polyline in x order, thinned to the first, lowest, highest and last
// point per pixel column: the same picture with at most four points a column.
std::vector<std::pair<double, double>> thin_polyline(
    const std::vector<std::pair<double, double>>& points);

}  // namespace fovea::runtime::report::detail
