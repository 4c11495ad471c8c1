// The linear softening law of a crack's separation (nmm/cohesive_law.hpp).
#include "nmm/cohesive_law.hpp"

#include <algorithm>
#include <cmath>

namespace nmmkit::nmm {

namespace {

struct Shape {
  double peak, d0, dc;  // T* (Pa), δ0, δc (m)
};

Shape shape(double tensile, double kn, double gf) {
  Shape s;
  s.peak = std::min(tensile, std::sqrt(2 * gf * kn));
  s.d0 = s.peak / kn;
  s.dc = std::max(2 * gf / s.peak, s.d0);
  return s;
}

/// The envelope s(δ) (Pa) and its integral from 0 (J/m²).
double envelope(const Shape& s, double d) {
  if (d <= s.d0) return s.peak * d / s.d0;
  if (d >= s.dc) return 0;
  return s.peak * (s.dc - d) / (s.dc - s.d0);
}
double envelope_area(const Shape& s, double d) {
  if (d <= s.d0) return 0.5 * s.peak * d * d / s.d0;
  const double e = std::min(d, s.dc);
  return 0.5 * s.peak * s.d0 + 0.5 * (s.peak + envelope(s, e)) * (e - s.d0);
}

}  // namespace

double cohesive_critical_separation(double tensile, double kn, double gf) { return shape(tensile, kn, gf).dc; }

CohesivePoint cohesive_point(double tensile, double kn, double gf, double delta, double& max_separation) {
  const Shape s = shape(tensile, kn, gf);
  if (delta > max_separation) max_separation = delta;
  CohesivePoint p;
  const double dmax = max_separation;
  if (dmax <= 0) return p;
  const double smax = envelope(s, dmax);
  // W = ∫ s − ½ s(δmax) δmax: zero on the rise (a spring), G_f from δc on.
  p.dissipated = dmax <= s.d0 ? 0.0 : envelope_area(s, dmax) - 0.5 * smax * dmax;
  if (delta <= 0) return p;
  p.traction = smax * delta / dmax;  // δ = δmax on the envelope, below it the secant
  p.stored = 0.5 * p.traction * delta;
  return p;
}

}  // namespace nmmkit::nmm
