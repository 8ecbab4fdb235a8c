#include "runtime/app/cli_values.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <istream>

#include <fmt/format.h>

#include "runtime/byte_size.h"
#include "runtime/duration.h"

namespace fovea::runtime::app {

namespace {

template <class T>
std::optional<T> parse_number(std::string_view s) {
    T out{};
    const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
    return out;
}

// A CLI11 validator from `convert`: the option's value as text, or nullopt when the
// text is none; then `message`, with "{}" standing for the text.
CLI::Validator converter(std::function<std::optional<std::string>(const std::string&)> convert,
                         std::string message) {
    return CLI::Validator(
        [convert = std::move(convert), message = std::move(message)](std::string& text) {
            auto value = convert(text);
            if (!value) return fmt::format(fmt::runtime(message), text);
            text = std::move(*value);
            return std::string();
        },
        "");
}

}  // namespace

CLI::Validator duration_ns(std::string_view examples, bool allow_zero) {
    return converter(
        [allow_zero](const std::string& text) -> std::optional<std::string> {
            const auto ns = runtime::parse_duration(text);
            if (!ns || (*ns == 0 && !allow_zero)) return std::nullopt;
            return std::to_string(*ns);
        },
        fmt::format("\"{{}}\" is not a duration (try {})", examples));
}

CLI::Validator speed_factor() {
    return converter(
        [](const std::string& text) -> std::optional<std::string> {
            if (text == "max") return "0";
            const auto factor = parse_number<double>(text);
            if (!factor || !(*factor > 0 && *factor <= 1000)) return std::nullopt;
            return text;
        },
        "\"{}\" must be a factor in (0, 1000] or max");
}

std::optional<PixelSize> parse_pixel_size(std::string_view text) {
    const auto x = text.find_first_of("xX");
    if (x == std::string_view::npos) return std::nullopt;
    const auto width = parse_number<int>(text.substr(0, x));
    const auto height = parse_number<int>(text.substr(x + 1));
    if (!width || !height) return std::nullopt;
    return PixelSize{*width, *height};
}

std::istream& operator>>(std::istream& in, PixelSize& size) {
    std::string text;
    in >> text;
    if (const auto parsed = parse_pixel_size(text))
        size = *parsed;
    else
        in.setstate(std::ios::failbit);
    return in;
}

CLI::Validator pixel_size(int min, int max, std::string hint) {
    return converter(
        [min, max](const std::string& text) -> std::optional<std::string> {
            const auto size = parse_pixel_size(text);
            if (!size || std::min(size->width, size->height) < min ||
                std::max(size->width, size->height) > max)
                return std::nullopt;
            return text;
        },
        "must be WIDTHxHEIGHT, " + hint);
}

CLI::Validator whole_number(std::uint64_t min, std::uint64_t max, std::string message) {
    return converter(
        [min, max](const std::string& text) -> std::optional<std::string> {
            const auto n = parse_number<std::uint64_t>(text);
            if (!n || *n < min || *n > max) return std::nullopt;
            return std::to_string(*n);
        },
        std::move(message));
}

CLI::Validator byte_size(std::uint64_t min, std::string message) {
    return converter(
        [min](const std::string& text) -> std::optional<std::string> {
            const auto bytes = runtime::parse_byte_size(text);
            if (!bytes || *bytes < min) return std::nullopt;
            return std::to_string(*bytes);
        },
        std::move(message));
}

CLI::Validator real_number(double min, double max, bool above_min, std::string message) {
    return converter(
        [=](const std::string& text) -> std::optional<std::string> {
            const auto x = parse_number<double>(text);
            if (!x || !std::isfinite(*x) || *x < min || (above_min && *x == min) || *x > max)
                return std::nullopt;
            return text;
        },
        std::move(message));
}

CLI::Validator one_of(std::vector<std::string> words, std::string message) {
    return converter(
        [words = std::move(words)](const std::string& text) -> std::optional<std::string> {
            if (std::find(words.begin(), words.end(), text) == words.end()) return std::nullopt;
            return text;
        },
        std::move(message));
}

CLI::Option* repeatable(CLI::Option* option) {
    return option->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)->allow_extra_args(false);
}

}  // namespace fovea::runtime::app
