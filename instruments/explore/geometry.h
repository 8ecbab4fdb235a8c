#pragma once
// Where the parallel-coordinates plot lies in an image: the axes evenly spaced between
// side margins, each spanning the plot's rows, with room above for names and below for
// values. The rasteriser, the panel's painter and its hit tests all measure with this.
// Pure: any thread.

#include <cmath>
#include <cstddef>
#include <vector>

namespace fovea::instruments::explore {

struct PlotGeometry {
    int width = 0, height = 0;
    int top = 0;                 // the first row of the plot (height 1 of every axis)
    int rows = 0;                // rows of the plot; height 0 is at row top + rows
    std::vector<double> axis_x;  // centre of each axis line, in pixels

    // Continuous y of a height (pixel row r covers [r, r + 1)).
    double y_of(double h) const { return top + (1.0 - h) * rows; }
    double height_at(double y) const { return 1.0 - (y - top) / rows; }
    // The pixel columns of strip s (between axes s and s + 1): [begin, end).
    int strip_begin(std::size_t s) const { return static_cast<int>(std::lround(axis_x[s])); }
    int strip_end(std::size_t s) const { return static_cast<int>(std::lround(axis_x[s + 1])); }
    std::size_t strips() const { return axis_x.size() < 2 ? 0 : axis_x.size() - 1; }
};

struct PlotMargins {
    int left = 56, right = 56, top = 44, bottom = 30;
};

PlotGeometry plot_geometry(int width, int height, std::size_t axes, PlotMargins margins = {});

}  // namespace fovea::instruments::explore
