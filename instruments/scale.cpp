#include "instruments/scale.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace fovea::instruments {

std::vector<double> nice_ticks(double lo, double hi, int max_ticks) {
    std::vector<double> out;
    if (!(hi > lo) || max_ticks < 2 || !std::isfinite(lo) || !std::isfinite(hi)) return out;
    const double raw = (hi - lo) / (max_ticks - 1);
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    double step = magnitude * 10.0;
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
        if (magnitude * m >= raw * (1.0 - 1e-9)) {
            step = magnitude * m;
            break;
        }
    }
    const double first = std::ceil(lo / step - 1e-9) * step;
    for (int i = 0;; ++i) {
        const double v = first + i * step;
        if (v > hi + step * 1e-9) break;
        out.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);  // no "-0"
    }
    return out;
}

double value_fraction(double value, double lo, double hi) {
    if (std::isnan(value) || !(hi > lo)) return 0.0;
    return std::clamp((value - lo) / (hi - lo), 0.0, 1.0);
}

double value_to_angle_deg(double value, double lo, double hi) {
    return kGaugeStartDeg - kGaugeSweepDeg * value_fraction(value, lo, hi);
}

namespace {

std::string integer_in_base(double value, int bits_per_digit, int digits, const char* prefix) {
    const double rounded = std::round(value);
    const bool negative = rounded < 0;
    // Beyond 2^63 a double has no integer meaning worth showing digit by digit.
    const std::uint64_t magnitude =
        std::abs(rounded) >= 9.2e18 ? UINT64_MAX : static_cast<std::uint64_t>(std::abs(rounded));
    std::string d;
    for (std::uint64_t m = magnitude; m != 0; m >>= bits_per_digit)
        d.insert(d.begin(), "0123456789ABCDEF"[m & ((1u << bits_per_digit) - 1)]);
    while (static_cast<int>(d.size()) < std::max(digits, 1)) d.insert(d.begin(), '0');
    if (bits_per_digit == 1) {  // group binary digits in fours from the right
        std::string grouped;
        for (std::size_t i = 0; i < d.size(); ++i) {
            if (i > 0 && (d.size() - i) % 4 == 0) grouped += ' ';
            grouped += d[i];
        }
        d = grouped;
    }
    return std::string(negative ? "-" : "") + prefix + d;
}

}  // namespace

std::string format_value(double value, NumberBase base, int decimals, int digits) {
    if (std::isnan(value)) return "--";
    if (std::isinf(value)) return value > 0 ? "+inf" : "-inf";
    switch (base) {
        case NumberBase::Hexadecimal:
            return integer_in_base(value, 4, digits, "0x");
        case NumberBase::Binary:
            return integer_in_base(value, 1, digits, "0b");
        case NumberBase::Decimal:
            break;
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 9), value);
    std::string s = buf;
    if (s.starts_with("-") && s.find_first_not_of("-0.") == std::string::npos)
        s.erase(0, 1);  // no "-0.0"
    return s;
}

std::string format_tick(double value, double step) {
    int decimals = 0;
    for (double s = step; decimals < 6 && std::abs(s - std::round(s)) > 1e-6 * std::max(1.0, s);
         s *= 10)
        ++decimals;
    return format_value(value, NumberBase::Decimal, decimals);
}

}  // namespace fovea::instruments
