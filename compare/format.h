// Number formatting shared by the reports (markdown tables, figure titles, console lines).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace selfright::compare {

/// Fixed with `prec` decimals or, with general = true, %g with `prec` significant digits;
/// "n/a" for NaN (a quantity the data do not define, e.g. no boundary).
inline std::string Fmt(double v, int prec = 3, bool general = false) {
  if (std::isnan(v)) return "n/a";
  char b[48];
  if (general)
    std::snprintf(b, sizeof b, "%.*g", prec, v);
  else
    std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

/// Joules as millijoules with three decimals (the precision users read energies to).
inline std::string Mj(double joules) {
  char b[48];
  std::snprintf(b, sizeof b, "%.3f", joules * 1e3);
  return b;
}

/// %g with `digits` significant digits (axis values, parameters in titles).
inline std::string G(double v, int digits = 6) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

/// Text made safe inside HTML elements and attribute values.
inline std::string HtmlEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace selfright::compare
