#pragma once
// The golden-image policy of every suite: how far a test's picture may be from its
// golden image, and when golden images are rewritten instead of compared
// (tests/support/golden.h compares QImages by it; the volume renderer's tests compare
// its RGBA8 buffers by it directly).
//
// FOVEA_UPDATE_GOLDEN=1 (any value but empty or 0) rewrites the golden images instead of
// comparing; look at each before committing it.
//
//   A pixel differs when one of its channels (R, G, B or A, 8 bits, straight alpha)
//   differs by more than `channel` levels. A picture matches its golden image when both
//   have the same size and fewer than `pixels` (a fraction) of its pixels differ.
//
// kGoldenTolerance, 40 levels and 0.5 %, is for what QPainter draws with text and
// antialiased lines (instruments, the board, the alarm banner and list): another build
// of Qt or FreeType may move an edge or a glyph by a fraction of a pixel, which changes
// edge pixels a lot and no others. Two suites are stricter, because less of their
// pictures can legitimately move:
// - kSdofTolerance, 32 levels and 0.3 % (tests/sdof): the panel is mostly the blur
//   compositor's integer arithmetic, the same on every machine; only the tiles' text
//   and sparklines come from QPainter, and blurred they change by fewer levels.
// - kVolumeTolerance, 24 levels and 0.5 %, plus a mean channel difference of at most
//   1 level (tests/volume): no text at all; the ray caster's floating point may round
//   differently with another compiler or instruction set (the x86-64-v3 caster), which
//   moves many pixels by a level and very few by more.
// Tests that check a property rather than a golden (a region is sharp, a region is
// blurred) measure max_channel_difference() themselves.
// Any thread.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>
#include <string_view>

namespace fovea::testing {

inline bool updating_goldens() {
    const char* v = std::getenv("FOVEA_UPDATE_GOLDEN");
    return v && *v && std::string_view(v) != "0";
}

struct Tolerance {
    int channel = 40;       // a pixel differs when a channel differs by more than this
    double pixels = 0.005;  // fewer than this fraction of the pixels may differ
    double mean = 255.0;    // the mean difference over all channel values may not exceed this
};

inline constexpr Tolerance kGoldenTolerance{.channel = 40, .pixels = 0.005};
inline constexpr Tolerance kSdofTolerance{.channel = 32, .pixels = 0.003};
inline constexpr Tolerance kVolumeTolerance{.channel = 24, .pixels = 0.005, .mean = 1.0};

struct ImageDiff {
    std::size_t pixels = 0;
    std::size_t differing = 0;  // pixels with a channel beyond Tolerance::channel
    int max_channel = 0;        // the largest difference of one channel value
    double mean_channel = 0.0;  // the mean difference over all channel values

    double differing_fraction() const {
        return pixels ? static_cast<double>(differing) / static_cast<double>(pixels) : 0.0;
    }
    bool within(const Tolerance& t) const {
        return differing_fraction() < t.pixels && mean_channel <= t.mean;
    }
    std::string str() const {
        return std::to_string(differing) + " of " + std::to_string(pixels) + " pixels (" +
               std::to_string(differing_fraction() * 100) + " %) differ, the largest channel by " +
               std::to_string(max_channel) + ", the mean by " + std::to_string(mean_channel);
    }
};

// Accumulates rows of 4-channel 8-bit pixels (RGBA, or any order both sides share).
class ImageDiffer {
  public:
    explicit ImageDiffer(int channel_threshold) : threshold_(channel_threshold) {}

    void add_row(const std::uint8_t* a, const std::uint8_t* b, std::size_t pixels) {
        for (std::size_t i = 0; i < pixels; ++i) {
            int worst = 0;
            for (int c = 0; c < 4; ++c) {
                const int d =
                    std::abs(static_cast<int>(a[4 * i + c]) - static_cast<int>(b[4 * i + c]));
                worst = std::max(worst, d);
                total_ += static_cast<std::uint64_t>(d);
            }
            diff_.max_channel = std::max(diff_.max_channel, worst);
            diff_.differing += worst > threshold_;
        }
        diff_.pixels += pixels;
    }
    ImageDiff result() const {
        ImageDiff d = diff_;
        d.mean_channel =
            d.pixels ? static_cast<double>(total_) / (4.0 * static_cast<double>(d.pixels)) : 0.0;
        return d;
    }

  private:
    int threshold_;
    ImageDiff diff_;
    std::uint64_t total_ = 0;
};

// Two RGBA8 buffers of one size (width * height * 4 bytes each).
inline ImageDiff diff_rgba8(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b,
                            int channel_threshold) {
    ImageDiffer differ(channel_threshold);
    differ.add_row(a.data(), b.data(), std::min(a.size(), b.size()) / 4);
    return differ.result();
}

}  // namespace fovea::testing
