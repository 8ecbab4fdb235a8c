#pragma once
// Scale arithmetic shared by the painters: tick positions, value-to-position and
// value-to-angle mappings, and the text of read-outs. Pure functions, any thread.

#include <string>
#include <vector>

#include "instruments/spec.h"

namespace fovea::instruments {

// "Nice" tick values (steps of 1, 2 or 5 times a power of ten) covering [lo, hi] with
// at most `max_ticks` ticks; always includes the ends' nearest ticks inside the range.
std::vector<double> nice_ticks(double lo, double hi, int max_ticks);

// The gauge sweeps 270 degrees clockwise from the lower left (225 degrees,
// mathematical orientation: counter-clockwise from the positive x axis) to the lower
// right (-45 degrees); values outside [lo, hi] are clamped to the ends.
inline constexpr double kGaugeStartDeg = 225.0;
inline constexpr double kGaugeSweepDeg = 270.0;
double value_to_angle_deg(double value, double lo, double hi);

// Fraction of the way from lo to hi, clamped to [0, 1]; NaN maps to 0.
double value_fraction(double value, double lo, double hi);

// Read-out text: decimal with `decimals`; hexadecimal "0x1F" and binary "0b1010 0011"
// of the value rounded to an integer, zero-padded to `digits`, negative with a minus.
std::string format_value(double value, NumberBase base, int decimals, int digits = 0);

// Tick label text: as few decimals as the step needs.
std::string format_tick(double value, double step);

}  // namespace fovea::instruments
