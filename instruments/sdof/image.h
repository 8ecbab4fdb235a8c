#pragma once
// Pixel buffers of the SDOF compositor: 8-bit RGBA with premultiplied alpha, bytes in
// the order R, G, B, A (QImage::Format_RGBA8888_Premultiplied has this layout, so a
// QImage can be viewed without a copy). Premultiplied because blurring straight alpha
// bleeds the colour of transparent pixels into their neighbours.
// Views do not own their pixels; RgbaImage does. Any thread; a view written by one
// thread must not be read or written by another at the same time.

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fovea::instruments::sdof {

struct RgbaView {
    std::uint8_t* pixels = nullptr;
    int width = 0;
    int height = 0;
    std::ptrdiff_t stride = 0;  // bytes from one row to the next (at least 4 * width)

    std::uint8_t* row(int y) const { return pixels + y * stride; }
    std::uint8_t* at(int x, int y) const { return row(y) + 4 * x; }
};

struct ConstRgbaView {
    const std::uint8_t* pixels = nullptr;
    int width = 0;
    int height = 0;
    std::ptrdiff_t stride = 0;

    ConstRgbaView() = default;
    ConstRgbaView(const std::uint8_t* p, int w, int h, std::ptrdiff_t s)
        : pixels(p), width(w), height(h), stride(s) {}
    ConstRgbaView(const RgbaView& v)
        : pixels(v.pixels), width(v.width), height(v.height), stride(v.stride) {}

    const std::uint8_t* row(int y) const { return pixels + y * stride; }
    const std::uint8_t* at(int x, int y) const { return row(y) + 4 * x; }
};

// An owning, tightly packed image, initially transparent black.
class RgbaImage {
  public:
    RgbaImage() = default;
    RgbaImage(int width, int height)
        : width_(width), height_(height), bytes_(static_cast<std::size_t>(width) * height * 4, 0) {
        assert(width >= 0 && height >= 0);
    }

    int width() const { return width_; }
    int height() const { return height_; }
    RgbaView view() { return {bytes_.data(), width_, height_, std::ptrdiff_t{4} * width_}; }
    ConstRgbaView view() const {
        return {bytes_.data(), width_, height_, std::ptrdiff_t{4} * width_};
    }
    std::uint8_t* at(int x, int y) {
        return bytes_.data() + (static_cast<std::size_t>(y) * width_ + x) * 4;
    }
    const std::uint8_t* at(int x, int y) const {
        return bytes_.data() + (static_cast<std::size_t>(y) * width_ + x) * 4;
    }
    const std::vector<std::uint8_t>& bytes() const { return bytes_; }

  private:
    int width_ = 0;
    int height_ = 0;
    std::vector<std::uint8_t> bytes_;
};

}  // namespace fovea::instruments::sdof
