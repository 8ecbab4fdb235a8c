#include "instruments/volume/png.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include <png.h>

namespace fovea::instruments::volume {

// libpng's simplified API (png_image_*, libpng 1.6) catches libpng's errors itself
// (its own setjmp) and returns 0 with the message in png_image::message, so no longjmp
// ever crosses our frames.

namespace {

// Larger images are refused before anything is allocated (a corrupt header can claim
// 2^31 x 2^31 pixels): 16k x 16k, far above any render or golden.
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 28;

models::Unexpected<models::Diagnostic> failure(const std::string& file, std::string message) {
    return models::unexpected(models::Diagnostic{.file = file, .message = std::move(message)});
}

// Frees what libpng allocated for an image, on every path out.
struct ImageGuard {
    png_image& image;
    ~ImageGuard() { png_image_free(&image); }
};

png_image rgba_image(std::uint32_t width, std::uint32_t height) {
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    image.width = width;
    image.height = height;
    image.format = PNG_FORMAT_RGBA;
    return image;
}

std::vector<std::uint8_t> straight_alpha(std::span<const std::uint8_t> premultiplied) {
    std::vector<std::uint8_t> out(premultiplied.size());
    for (std::size_t i = 0; i + 3 < premultiplied.size(); i += 4) {
        const std::uint8_t* p = &premultiplied[i];
        const int a = p[3];
        for (int c = 0; c < 3; ++c)
            out[i + c] = a == 0 ? 0
                         : a == 255
                             ? p[c]
                             : static_cast<std::uint8_t>(std::min(255, (p[c] * 255 + a / 2) / a));
        out[i + 3] = p[3];
    }
    return out;
}

}  // namespace

models::Expected<std::vector<std::uint8_t>, models::Diagnostic> encode_png(
    int width, int height, std::span<const std::uint8_t> premultiplied_rgba) {
    if (width <= 0 || height <= 0 ||
        static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) > kMaxPixels)
        return failure({}, "encode_png(): cannot encode an image of " + std::to_string(width) +
                               "x" + std::to_string(height) + " pixels");
    const std::size_t expected = static_cast<std::size_t>(width) * height * 4;
    if (premultiplied_rgba.size() != expected)
        return failure({}, "encode_png(): a " + std::to_string(width) + "x" +
                               std::to_string(height) + " image has " + std::to_string(expected) +
                               " bytes, got " + std::to_string(premultiplied_rgba.size()));
    const std::vector<std::uint8_t> straight = straight_alpha(premultiplied_rgba);
    png_image image =
        rgba_image(static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height));
    const ImageGuard guard{image};
    png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(image);
    std::vector<std::uint8_t> bytes(size);
    if (!png_image_write_to_memory(&image, bytes.data(), &size, 0, straight.data(), 0, nullptr))
        return failure({}, std::string("encode_png(): libpng: ") + image.message);
    bytes.resize(size);
    return bytes;
}

models::Expected<void, models::Diagnostic> write_png(
    const std::filesystem::path& file, int width, int height,
    std::span<const std::uint8_t> premultiplied_rgba) {
    auto bytes = encode_png(width, height, premultiplied_rgba);
    if (!bytes) {
        models::Diagnostic d = std::move(bytes).error();
        d.file = file.string();
        return models::unexpected(std::move(d));
    }
    std::ofstream out(file, std::ios::binary);
    if (!out) return failure(file.string(), std::string("cannot create: ") + std::strerror(errno));
    if (!out.write(reinterpret_cast<const char*>(bytes->data()),
                   static_cast<std::streamsize>(bytes->size())) ||
        !out.flush())
        return failure(file.string(), std::string("cannot write: ") + std::strerror(errno));
    return {};
}

models::Expected<PngImage, models::Diagnostic> decode_png(std::span<const std::uint8_t> bytes,
                                                          const std::string& name) {
    png_image image = rgba_image(0, 0);
    const ImageGuard guard{image};
    if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()))
        return failure(name, std::string("not a PNG image (libpng: ") + image.message + ")");
    if (static_cast<std::uint64_t>(image.width) * image.height > kMaxPixels)
        return failure(name, "the PNG image is " + std::to_string(image.width) + "x" +
                                 std::to_string(image.height) +
                                 " pixels, more than this reader takes");
    image.format = PNG_FORMAT_RGBA;
    PngImage out;
    out.width = static_cast<int>(image.width);
    out.height = static_cast<int>(image.height);
    out.rgba.resize(PNG_IMAGE_SIZE(image));
    if (!png_image_finish_read(&image, nullptr, out.rgba.data(), 0, nullptr))
        return failure(name, std::string("corrupt PNG image (libpng: ") + image.message + ")");
    return out;
}

models::Expected<PngImage, models::Diagnostic> read_png(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return failure(file.string(), std::string("cannot open: ") + std::strerror(errno));
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                          std::istreambuf_iterator<char>());
    if (in.bad())
        return failure(file.string(), std::string("cannot read: ") + std::strerror(errno));
    return decode_png(bytes, file.string());
}

}  // namespace fovea::instruments::volume
