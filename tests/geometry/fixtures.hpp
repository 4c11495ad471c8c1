#pragma once
// Small shapes shared by the geometry tests (header-only).
#include <cmath>

#include "geometry/polygon.hpp"

namespace nmmkit::geometry::test {

inline constexpr double kPi = 3.14159265358979323846;

/// The rectangle [x0, x1] × [y0, y1], counter-clockwise from (x0, y0).
inline Polygon rectangle(double x0, double x1, double y0, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

/// Regular n-gon of radius r about c, a vertex at angle 0.
inline Polygon regular_polygon(int n, double r, const Vec2& c = Vec2::Zero()) {
  Polygon ring;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * kPi * k / n;
    ring.push_back(c + r * Vec2(std::cos(t), std::sin(t)));
  }
  return ring;
}

}  // namespace nmmkit::geometry::test
