// Pressure on a hole (Lamé cylinder) and body force (a column under its own weight).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "pipeline.hpp"

namespace nmmkit::testing {
namespace {

// Lamé, plane strain: u(r) = p a² / ((b² − a²) 2G) · ((1 − 2ν) r + b² / r),
// σθθ(r) = p a² / (b² − a²) · (1 + b² / r²). Constant-strain covers with h = 0.05 at the
// bore: about 0.5 % error; 1.5 % tolerance (the polygonal bore adds 1e-5). The element
// stress is compared with the closed form at the element's centroid: the hoop stress
// changes by 8 % across one element there.
TEST(Loads, LameCylinderUnderInternalPressure) {
  const double a = 1, b = 4, p = 20e6, E = 200e9, nu = 0.3, G = E / (2 * (1 + nu));
  auto u = [&](double r) { return p * a * a / ((b * b - a * a) * 2 * G) * ((1 - 2 * nu) * r + b * b / r); };
  const Solved s = solve_deck(source_path("tests/verification/decks/lame.lua"));
  const Vec2 c = s.element_centroid_at({2.0, 1e-4});
  const double r = c.norm(), theta = std::atan2(c.y(), c.x());
  const double k = p * a * a / (b * b - a * a);
  // σyy = σθθ cos²θ + σrr sin²θ, with σrr = k (1 − b²/r²), σθθ = k (1 + b²/r²).
  const double hoop_r2 = k * (1 + b * b / (r * r)) * std::pow(std::cos(theta), 2) +
                         k * (1 - b * b / (r * r)) * std::pow(std::sin(theta), 2);
  std::printf("lame: u(a) %.6g vs %.6g, u(2) %.6g vs %.6g, hoop(2) %.5g vs %.5g\n", s.probe("ux_bore"), u(a),
              s.probe("ux_r2"), u(2), s.probe("syy_r2"), hoop_r2);
  EXPECT_NEAR(s.probe("ux_bore"), u(a), 0.015 * u(a));
  EXPECT_NEAR(s.probe("ux_r2"), u(2), 0.015 * u(2));
  EXPECT_NEAR(s.probe("syy_r2"), hoop_r2, 0.015 * hoop_r2);
}

// Self-weight with roller sides: the stress is linear in depth; a constant-strain
// element holds about its value at the element centroid, where it is compared (1 %).
TEST(Loads, ColumnUnderSelfWeight) {
  const Solved s = solve_deck(source_path("tests/verification/decks/gravity_column.lua"));
  const double depth = 10.0 - s.element_centroid_at({1.0, 5.0}).y();
  const double syy = -2700 * 9.81 * depth, sxx = 0.2 / 0.8 * syy;
  std::printf("column: syy %.6g vs %.6g, sxx %.6g vs %.6g\n", s.probe("syy_mid"), syy, s.probe("sxx_mid"), sxx);
  EXPECT_NEAR(s.probe("syy_mid"), syy, 0.01 * std::abs(syy));
  EXPECT_NEAR(s.probe("sxx_mid"), sxx, 0.02 * std::abs(sxx));
  // The top settles by ∫₀ᴴ εyy dy = −ρ g H² / (2 M), with the constrained modulus
  // M = E(1−ν)/((1+ν)(1−2ν)): an integral of the strain, so 1 %.
  const double M = 30e9 * 0.8 / (1.2 * 0.6), settle = -2700 * 9.81 * 100.0 / (2 * M);
  std::printf("column: top uy %.6g vs %.6g\n", s.probe("uy_top"), settle);
  EXPECT_NEAR(s.probe("uy_top"), settle, 0.01 * std::abs(settle));
}

}  // namespace
}  // namespace nmmkit::testing
