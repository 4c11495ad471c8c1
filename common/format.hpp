#pragma once
// Numbers and points in messages: short, and the same in every message.
#include <cstdio>
#include <string>

namespace nmmkit {

/// A number with three significant digits ("2.5e-06").
inline std::string fmt_g(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

/// A point as "(x, y)" with four significant digits; P needs x() and y().
template <class P>
std::string fmt_point(const P& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.4g, %.4g)", p.x(), p.y());
  return buf;
}

}  // namespace nmmkit
