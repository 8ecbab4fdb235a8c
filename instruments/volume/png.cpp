#include "instruments/volume/png.h"

#include <cstring>
#include <fstream>

#include <zlib.h>

namespace fovea::instruments::volume {

namespace {

constexpr std::uint8_t kSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};

void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<std::uint8_t>(v >> s));
}
std::uint32_t get32(const std::uint8_t* p) {
    return static_cast<std::uint32_t>(p[0]) << 24 | static_cast<std::uint32_t>(p[1]) << 16 |
           static_cast<std::uint32_t>(p[2]) << 8 | p[3];
}

void chunk(std::vector<std::uint8_t>& out, const char type[4],
           const std::vector<std::uint8_t>& data) {
    put32(out, static_cast<std::uint32_t>(data.size()));
    const std::size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data.begin(), data.end());
    put32(out, static_cast<std::uint32_t>(
                   crc32(0, out.data() + start, static_cast<uInt>(out.size() - start))));
}

int paeth(int a, int b, int c) {
    const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
    return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

}  // namespace

bool write_png(const std::filesystem::path& file, int width, int height,
               const std::vector<std::uint8_t>& rgba, std::string& error) {
    if (width <= 0 || height <= 0 || rgba.size() != static_cast<std::size_t>(width) * height * 4) {
        error = "image size does not match its pixels";
        return false;
    }
    // Rows with filter type 0 (None), straight alpha.
    std::vector<std::uint8_t> raw;
    raw.reserve(static_cast<std::size_t>(height) * (width * 4 + 1));
    for (int y = 0; y < height; ++y) {
        raw.push_back(0);
        for (int x = 0; x < width; ++x) {
            const std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
            const int a = p[3];
            for (int c = 0; c < 3; ++c)
                raw.push_back(a == 0     ? 0
                              : a == 255 ? p[c]
                                         : static_cast<std::uint8_t>(
                                               std::min(255, (p[c] * 255 + a / 2) / a)));
            raw.push_back(p[3]);
        }
    }
    uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
    std::vector<std::uint8_t> packed(packed_size);
    if (compress2(packed.data(), &packed_size, raw.data(), static_cast<uLong>(raw.size()), 6) !=
        Z_OK) {
        error = "zlib compression failed";
        return false;
    }
    packed.resize(packed_size);
    std::vector<std::uint8_t> out(kSignature, kSignature + 8), ihdr;
    put32(ihdr, static_cast<std::uint32_t>(width));
    put32(ihdr, static_cast<std::uint32_t>(height));
    ihdr.insert(ihdr.end(),
                {8, 6, 0, 0, 0});  // 8 bits, RGBA, deflate, adaptive filters, no interlace
    chunk(out, "IHDR", ihdr);
    chunk(out, "IDAT", packed);
    chunk(out, "IEND", {});
    std::ofstream f(file, std::ios::binary);
    if (!f || !f.write(reinterpret_cast<const char*>(out.data()),
                       static_cast<std::streamsize>(out.size()))) {
        error = "cannot write " + file.string();
        return false;
    }
    return true;
}

bool read_png(const std::filesystem::path& file, int& width, int& height,
              std::vector<std::uint8_t>& rgba, std::string& error) {
    std::ifstream f(file, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)),
                                          std::istreambuf_iterator<char>());
    if (bytes.size() < 8 || std::memcmp(bytes.data(), kSignature, 8) != 0) {
        error = file.string() + ": not a PNG file";
        return false;
    }
    std::vector<std::uint8_t> idat;
    int channels = 0;
    width = height = 0;
    for (std::size_t at = 8; at + 12 <= bytes.size();) {
        const std::uint32_t len = get32(&bytes[at]);
        if (at + 12 + len > bytes.size()) break;
        const std::string type(reinterpret_cast<const char*>(&bytes[at + 4]), 4);
        const std::uint8_t* d = &bytes[at + 8];
        if (type == "IHDR" && len >= 13) {
            width = static_cast<int>(get32(d));
            height = static_cast<int>(get32(d + 4));
            if (d[8] != 8 || (d[9] != 6 && d[9] != 2) || d[12] != 0) {
                error = file.string() + ": only 8-bit RGB or RGBA PNG without interlacing is read";
                return false;
            }
            channels = d[9] == 6 ? 4 : 3;
        } else if (type == "IDAT") {
            idat.insert(idat.end(), d, d + len);
        }
        at += 12 + len;
    }
    if (channels == 0 || width <= 0 || height <= 0) {
        error = file.string() + ": no image header";
        return false;
    }
    const std::size_t stride = static_cast<std::size_t>(width) * channels;
    uLongf raw_size = static_cast<uLongf>((stride + 1) * height);
    std::vector<std::uint8_t> raw(raw_size);
    if (uncompress(raw.data(), &raw_size, idat.data(), static_cast<uLong>(idat.size())) != Z_OK ||
        raw_size != raw.size()) {
        error = file.string() + ": corrupt image data";
        return false;
    }
    // Undo the per-row filters (PNG specification section 9).
    std::vector<std::uint8_t> prev(stride, 0), cur(stride);
    rgba.assign(static_cast<std::size_t>(width) * height * 4, 255);
    for (int y = 0; y < height; ++y) {
        const std::uint8_t* row = &raw[y * (stride + 1)];
        const int filter = row[0];
        for (std::size_t i = 0; i < stride; ++i) {
            const int a = i >= static_cast<std::size_t>(channels) ? cur[i - channels] : 0,
                      b = prev[i],
                      c = i >= static_cast<std::size_t>(channels) ? prev[i - channels] : 0;
            const int pred = filter == 1   ? a
                             : filter == 2 ? b
                             : filter == 3 ? (a + b) / 2
                             : filter == 4 ? paeth(a, b, c)
                                           : 0;
            cur[i] = static_cast<std::uint8_t>(row[1 + i] + pred);
        }
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < channels; ++c)
                rgba[(static_cast<std::size_t>(y) * width + x) * 4 + c] = cur[x * channels + c];
        std::swap(prev, cur);
    }
    return true;
}

}  // namespace fovea::instruments::volume
