#pragma once
// The values `fovea` options take, as CLI11 validators (checks) and transformers (which
// hand the option its value as text): durations ("2s", "500ms"), pixel sizes
// ("1280x720"), speed factors ("10", "max"), numbers in a range, one word of a list.
// Each message is written to follow the option's name, and "{}" in it stands for the
// text given: "--for" + "\"ten\" is not a duration (try 10s, 500ms, 2min)". cli.cpp
// prints them so.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/Error.hpp>  // Option.hpp and Validators.hpp need it first
#include <CLI/Option.hpp>
#include <CLI/Validators.hpp>

namespace fovea::runtime::app {

// A duration as runtime/duration.h reads it, handed on as nanoseconds (an integer
// option). `examples` goes into the message ("10s, 500ms, 2min"); without `allow_zero`
// "0s" is refused.
CLI::Validator duration_ns(std::string_view examples, bool allow_zero);

// A factor in (0, 1000], or "max" (handed on as 0: as fast as possible).
CLI::Validator speed_factor();

// WIDTHxHEIGHT (or WIDTHXHEIGHT), each from `min` to `max` pixels. `hint` ends the
// message: "must be WIDTHxHEIGHT, " + hint.
struct PixelSize {
    int width = 0;
    int height = 0;
};
std::optional<PixelSize> parse_pixel_size(std::string_view text);
std::istream& operator>>(std::istream& in, PixelSize& size);  // how CLI11 converts
CLI::Validator pixel_size(int min, int max, std::string hint);

// A whole number from `min` to `max`, handed on in plain decimal (no octal or hex).
CLI::Validator whole_number(std::uint64_t min, std::uint64_t max, std::string message);

// A size in bytes ("1GB", "64MiB", "500kB", "4096"; decimal and binary units as IEC
// 80000-13, as [record] rotate_size reads them) from `min` bytes, handed on as bytes.
CLI::Validator byte_size(std::uint64_t min, std::string message);

// A finite number from `min` to `max`; `above_min` excludes `min` itself.
CLI::Validator real_number(double min, double max, bool above_min, std::string message);

// One of `words`, exactly.
CLI::Validator one_of(std::vector<std::string> words, std::string message);

// A list option given once per value (--log a.log --log b.log) keeps every value; what
// follows a value is not taken as another one (it may be the PROJECT).
CLI::Option* repeatable(CLI::Option* option);

}  // namespace fovea::runtime::app
