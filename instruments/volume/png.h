#pragma once
// PNG (ISO/IEC 15948) writing and reading of 8-bit RGBA images, with zlib, so that the
// headless `fovea volume` and the golden-image tests need no Qt. The reader takes
// 8-bit non-interlaced RGB or RGBA with any filter, which covers what we write and
// what image editors save. Any thread.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace fovea::instruments::volume {

// `rgba` is premultiplied (as the renderer writes it); the file stores straight alpha.
bool write_png(const std::filesystem::path& file, int width, int height,
               const std::vector<std::uint8_t>& rgba, std::string& error);
// Fills straight-alpha RGBA.
bool read_png(const std::filesystem::path& file, int& width, int& height,
              std::vector<std::uint8_t>& rgba, std::string& error);

}  // namespace fovea::instruments::volume
