#include "number_format.h"

#include <charconv>
#include <cmath>

namespace selfright::model {

std::string FormatDouble(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  // TOML needs a digit after the point or an exponent for floats; integers print as integers,
  // which TOML reads back as the same number.
  if (s == "inf") return "inf";
  return s;
}

double TrimRoundOff(double v) {
  if (!std::isfinite(v) || v == 0) return v;
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, kEchoDigits);
  double out = v;
  std::from_chars(buf, res.ptr, out);
  return out;
}

}  // namespace selfright::model
