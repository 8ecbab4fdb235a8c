#pragma once
// The explore renderers' output: opaque 8-bit RGBA, rows top to bottom, bytes R, G, B,
// A (QImage::Format_RGBA8888 has this layout). Plain data: any thread.

#include <cstdint>
#include <vector>

namespace fovea::instruments::explore {

struct Rgb {
    std::uint8_t r = 0, g = 0, b = 0;
    bool operator==(const Rgb&) const = default;
};

struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
    std::uint8_t* at(int x, int y) {
        return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
    }
    const std::uint8_t* at(int x, int y) const {
        return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
    }
};

// How focus and context look (ISA-101: grey is context; the focus colour is a blue, as
// the board's multi-source hues, never an alarm colour).
struct PlotStyle {
    Rgb background{20, 22, 27};
    Rgb context{150, 154, 162};
    Rgb focus_sparse{36, 122, 222};  // focus where few lines pass ...
    Rgb focus_dense{168, 224, 255};  // ... and where many do
    Rgb axis{196, 198, 204};
    float context_opacity = 0.8f;     // the densest context
    float focus_min_opacity = 0.5f;   // one whole focused line (the densest focus: 1)
    float histogram_opacity = 0.35f;  // the histograms' bars over the lines
    bool operator==(const PlotStyle&) const = default;
};

}  // namespace fovea::instruments::explore
