#pragma once
// PNG (ISO/IEC 15948) images of 8-bit RGBA through libpng, so that the headless
// `fovea volume`, `fovea render --panel volume` and the golden-image tests need no Qt.
// The reader takes any PNG libpng reads (grey, palette, 16-bit, interlaced) and gives
// 8-bit RGBA. Every failure, libpng's own included, is a Diagnostic naming the file.
// Any thread.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "models/expected.h"

namespace fovea::instruments::volume {

// Straight (not premultiplied) alpha, rows top to bottom, 4 bytes a pixel.
struct PngImage {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;
};

// `premultiplied_rgba` is what the renderer writes; the PNG stores straight alpha.
models::Expected<std::vector<std::uint8_t>, models::Diagnostic> encode_png(
    int width, int height, std::span<const std::uint8_t> premultiplied_rgba);
models::Expected<void, models::Diagnostic> write_png(
    const std::filesystem::path& file, int width, int height,
    std::span<const std::uint8_t> premultiplied_rgba);

// `name` is what errors call the bytes (a file name).
models::Expected<PngImage, models::Diagnostic> decode_png(std::span<const std::uint8_t> bytes,
                                                          const std::string& name);
models::Expected<PngImage, models::Diagnostic> read_png(const std::filesystem::path& file);

}  // namespace fovea::instruments::volume
