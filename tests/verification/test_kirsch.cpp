// Kirsch: a circular hole (a = 1) in plane strain under far-field σxx = −5 MPa,
// σyy = −10 MPa, quarter model (examples/kirsch). Closed forms (tension positive):
//   σθθ(r, θ) = (Sx+Sy)/2 (1 + a²/r²) − (Sx−Sy)/2 (1 + 3a⁴/r⁴) cos 2θ
//   u_r(a, θ) = a/(4G) [(Sx+Sy) + (Sx−Sy)(3 − 4ν) cos 2θ]   (excavation displacement)
// Tolerances from the issue: 5 % on the hoop stress at r = 1.2, 3 % on the wall
// displacement. The outer boundary at R = 20a perturbs both by about (a/R)² = 0.25 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "pipeline.hpp"

namespace nmmkit::testing {
namespace {

constexpr double Sx = -5e6, Sy = -10e6, a = 1.0, E = 10e9, nu = 0.25;
constexpr double G = E / (2 * (1 + nu));

double hoop(double r, double theta) {
  return (Sx + Sy) / 2 * (1 + a * a / (r * r)) - (Sx - Sy) / 2 * (1 + 3 * std::pow(a / r, 4)) * std::cos(2 * theta);
}
double wall_radial(double theta) { return a / (4 * G) * ((Sx + Sy) + (Sx - Sy) * (3 - 4 * nu) * std::cos(2 * theta)); }

TEST(Kirsch, HoopStressAndWallDisplacement) {
  const Solved s = solve_deck(source_path("examples/kirsch/deck.lua"), {{"h", "0.04"}});
  const double t0 = s.probe("syy_r12_t0"), t90 = s.probe("sxx_r12_t90");
  const double t45 = 0.5 * (s.probe("sxx_r12_t45") + s.probe("syy_r12_t45")) - s.probe("sxy_r12_t45");
  const double e0 = hoop(1.2, 0), e45 = hoop(1.2, M_PI / 4), e90 = hoop(1.2, M_PI / 2);
  std::printf("kirsch dofs %d: hoop(1.2, 0) %.4g vs %.4g; hoop(1.2, 45) %.4g vs %.4g; hoop(1.2, 90) %.4g vs %.4g\n",
              s.model->n_dofs(), t0, e0, t45, e45, t90, e90);
  EXPECT_NEAR(t0, e0, 0.05 * std::abs(e0));
  EXPECT_NEAR(t45, e45, 0.05 * std::abs(e45));
  EXPECT_NEAR(t90, e90, 0.05 * std::abs(e90));
  const double u0 = s.probe("ux_wall_t0"), u90 = s.probe("uy_wall_t90");
  std::printf("kirsch u_r(a, 0) %.5g vs %.5g; u_r(a, 90) %.5g vs %.5g\n", u0, wall_radial(0), u90,
              wall_radial(M_PI / 2));
  EXPECT_NEAR(u0, wall_radial(0), 0.03 * std::abs(wall_radial(0)));
  EXPECT_NEAR(u90, wall_radial(M_PI / 2), 0.03 * std::abs(wall_radial(M_PI / 2)));
}

}  // namespace
}  // namespace nmmkit::testing
