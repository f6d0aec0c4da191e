// How controllers write their commands back as text: degrees and metres, as the .task
// language does.
#pragma once

#include <cstdio>
#include <numbers>
#include <string>

namespace spbd::control {

// At most two decimals, no trailing zeros: 270, 1.5, -0.25.
inline std::string format_number(double x) {
  char text[48];
  std::snprintf(text, sizeof text, "%.2f", x);
  std::string s = text;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

inline std::string format_degrees(double radians) { return format_number(radians * 180 / std::numbers::pi); }

}  // namespace spbd::control
