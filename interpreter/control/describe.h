// How controllers write their commands back as text: degrees and metres, as the .task
// language does.
#pragma once

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace spbd::control {

// At most two decimals, no trailing zeros: 270, 1.5, -0.25; a huge number (a typo, or
// 1e308 typed to try) in six significant digits, 1e+308, not three hundred of them.
inline std::string format_number(double x) {
  char text[48];
  if (std::abs(x) >= 1e9) return std::snprintf(text, sizeof text, "%.6g", x), std::string(text);
  std::snprintf(text, sizeof text, "%.2f", x);
  std::string s = text;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

inline std::string format_degrees(double radians) { return format_number(radians * 180 / std::numbers::pi); }

}  // namespace spbd::control
