// PNG files through libpng: what the renderer writes reads back as the same pixels with
// straight alpha, PNGs of other kinds read as 8-bit RGBA, and every failure (libpng's
// own included) is a message naming the file, never a crash.
#include "instruments/volume/png.h"
#include "tests/support/files.h"

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <png.h>

namespace fs = std::filesystem;
using namespace fovea::instruments::volume;

namespace {

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

// A 3x2 premultiplied image: opaque, half transparent, fully transparent pixels.
const std::vector<std::uint8_t> kPremultiplied = {
    255, 0,  0,  255, 0,  128, 0,  128, 0, 0, 0, 0,  //
    10,  20, 30, 255, 50, 50,  50, 100, 1, 2, 3, 10,
};

}  // namespace

TEST(Png, WhatIsWrittenReadsBackWithStraightAlpha) {
    const auto bytes = encode_png(3, 2, kPremultiplied);
    ASSERT_TRUE(bytes) << bytes.error().str();
    const auto image = decode_png(*bytes, "memory");
    ASSERT_TRUE(image) << image.error().str();
    EXPECT_EQ(image->width, 3);
    EXPECT_EQ(image->height, 2);
    const std::vector<std::uint8_t> straight = {
        255, 0,  0,  255, 0,   255, 0,   128, 0,  0,  0,  0,  //
        10,  20, 30, 255, 128, 128, 128, 100, 26, 51, 77, 10,
    };
    EXPECT_EQ(image->rgba, straight);
}

TEST(Png, FilesRoundTrip) {
    const fovea::testing::TempDir dir("png_test");
    const fs::path file = dir / "round_trip.png";
    const auto written = write_png(file, 3, 2, kPremultiplied);
    ASSERT_TRUE(written) << written.error().str();
    const auto image = read_png(file);
    ASSERT_TRUE(image) << image.error().str();
    EXPECT_EQ(image->rgba[4 * 4 + 3], 100);
}

TEST(Png, SixteenBitGreyReadsAsEightBitRgba) {
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    image.width = 2;
    image.height = 1;
    image.format = PNG_FORMAT_LINEAR_Y;  // a 16-bit linear grey file
    const std::uint16_t grey[2] = {0, 65535};
    png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(image);
    std::vector<std::uint8_t> bytes(size);
    ASSERT_TRUE(png_image_write_to_memory(&image, bytes.data(), &size, 0, grey, 0, nullptr))
        << image.message;
    bytes.resize(size);
    const auto read = decode_png(bytes, "grey.png");
    ASSERT_TRUE(read) << read.error().str();
    EXPECT_EQ(read->rgba, (std::vector<std::uint8_t>{0, 0, 0, 255, 255, 255, 255, 255}));
}

TEST(Png, NotAPngIsAnErrorNamingTheFile) {
    const std::string text = "P3 not a png at all";
    const auto r = decode_png(
        std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), "dial.png");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().file, "dial.png");
    EXPECT_TRUE(contains(r.error().str(), "dial.png: error: not a PNG image")) << r.error().str();
}

// libpng fails in the middle of the image data (its error handler would longjmp): the
// simplified API turns that into a message.
TEST(Png, TruncatedAndCorruptImageDataAreErrors) {
    std::vector<std::uint8_t> big(64 * 64 * 4);
    for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<std::uint8_t>(i * 7);
    for (std::size_t i = 3; i < big.size(); i += 4) big[i] = 255;
    const auto bytes = encode_png(64, 64, big);
    ASSERT_TRUE(bytes);
    const std::vector<std::uint8_t> truncated(bytes->begin(), bytes->begin() + 80);
    const auto t = decode_png(truncated, "cut.png");
    ASSERT_FALSE(t);
    EXPECT_TRUE(contains(t.error().str(), "cut.png: error: corrupt PNG image (libpng: "))
        << t.error().str();

    std::vector<std::uint8_t> corrupt = *bytes;
    for (std::size_t i = 60; i < corrupt.size() - 20; i += 3) corrupt[i] ^= 0x5a;
    const auto c = decode_png(corrupt, "noise.png");
    ASSERT_FALSE(c);
    EXPECT_TRUE(contains(c.error().str(), "noise.png: error:")) << c.error().str();

    std::vector<std::uint8_t> header_only(bytes->begin(), bytes->begin() + 8);
    EXPECT_FALSE(decode_png(header_only, "sig.png"));
    EXPECT_FALSE(decode_png({}, "empty.png"));
}

TEST(Png, FileErrorsNameTheFile) {
    const auto missing = read_png("/nonexistent/golden.png");
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error().str(),
              "/nonexistent/golden.png: error: cannot open: No such file or directory");
    const auto unwritable = write_png("/nonexistent/out.png", 3, 2, kPremultiplied);
    ASSERT_FALSE(unwritable);
    EXPECT_EQ(unwritable.error().str(),
              "/nonexistent/out.png: error: cannot create: No such file or directory");
}

TEST(Png, PixelsThatDoNotMatchTheSizeAreRefused) {
    const auto r = write_png("never_written.png", 4, 2, kPremultiplied);
    ASSERT_FALSE(r);
    EXPECT_TRUE(
        contains(r.error().str(),
                 "never_written.png: error: encode_png(): a 4x2 image has 32 bytes, got 24"))
        << r.error().str();
    EXPECT_FALSE(fs::exists("never_written.png"));
    EXPECT_FALSE(encode_png(0, 2, {}));
}
