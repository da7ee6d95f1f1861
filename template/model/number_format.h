// Numbers as text: the one formatting rule for values that must read back exactly.
#pragma once

#include <string>

namespace selfright::model {

/// Shortest text that reads back as exactly `v` (std::to_chars); "inf" for infinity.
std::string FormatDouble(double v);

/// Significant digits kept of a value converted back to its file unit (radians to degrees): a
/// conversion leaves round-off near 1e-16 of the value, and a config value holds fewer digits.
inline constexpr int kEchoDigits = 12;
/// `v` rounded to kEchoDigits significant digits: 30 deg through radians reads 30, not
/// 29.999999999999996, and 1e-300 stays 1e-300 (a fixed number of decimals would make it 0).
double TrimRoundOff(double v);

}  // namespace selfright::model
