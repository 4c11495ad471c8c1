// Pressure on a hole (Lamé cylinder), body force (a column under its own weight) and a
// lithostatic initial stress in equilibrium with it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "common/input_error.hpp"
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

// A lithostatic initial stress (stress.initial{ lithostatic = { surface, k0 } }) is in
// equilibrium with gravity: sampled at the element centroids, a stress linear in y gives
// the consistent gravity loads exactly (∫ Bᵀσ dA = Bᵀ σ(centroid) A for constant B), so
// the static stage leaves the block where it is but for the fixities' own compliance:
// the rollers carry σyy (base) and σxx = k0 σyy (sides) by penalty springs k = factor E / h, which give
// way by u ≈ σxx h / (factor E) (1e-9 m here, 3e-5 of the weight's settlement). So the
// test: u within twice that bound, and 100 times smaller with a 100 times stiffer
// penalty (u ∝ 1/factor: no equilibrium error behind it). The same field as functions of
// (x, y) gives the same stresses to rounding; all PNMM (particle stresses at their
// centroids) holds it too. Gravity not along −y is refused at the stress.initial line.
TEST(Loads, LithostaticInitialStressIsInEquilibriumWithGravity) {
  const double H = 7, E = 20e9, rho_g = 2650 * 9.81;
  const std::string deck = source_path("tests/verification/decks/lithostatic.lua");
  for (const char* pnmm : {"0", "1"})
    for (const char* k0 : {"0.4", "1.3"}) {
      const Solved s = solve_deck(deck, {{"pnmm", pnmm}, {"k0", k0}});
      const Solved stiff = solve_deck(deck, {{"pnmm", pnmm}, {"k0", k0}, {"penalty", "1e6"}});
      const Solved f = solve_deck(deck, {{"pnmm", pnmm}, {"k0", k0}, {"form", "functions"}});
      const double u = s.model->displacement.cwiseAbs().maxCoeff();
      const double u_stiff = stiff.model->displacement.cwiseAbs().maxCoeff();
      double h = 0;
      for (Id e = 0; e < s.model->n_elements(); ++e) h = std::max(h, s.model->space->size(e));
      const double compliance = std::max(1.0, std::stod(k0)) * rho_g * H * h / (1e4 * E);  // m: base or sides
      double dsigma = 0, sigma = 0;
      for (Id e = 0; e < s.model->n_elements(); ++e) {
        dsigma = std::max(dsigma, (s.model->stress[e] - f.model->stress[e]).cwiseAbs().maxCoeff());
        sigma = std::max(sigma, s.model->stress[e].cwiseAbs().maxCoeff());
      }
      // The stress of the element holding (3.3, 2.0) is the field at its centroid.
      const double syy = -rho_g * (H - stiff.element_centroid_at({3.3, 2.0}).y());
      const Eigen::Vector3d at = stiff.stress_at({3.3, 2.0});
      std::printf("lithostatic (pnmm %s, k0 %s): max |u| %.3g m (penalty bound %.3g), x100 penalty %.3g m; stress by "
                  "functions %.2g of max; syy %.8g vs %.8g\n",
                  pnmm, k0, u, compliance, u_stiff, dsigma / sigma, at[1], syy);
      EXPECT_LT(u, 2 * compliance);
      EXPECT_LT(u_stiff, 0.02 * u);
      EXPECT_LT(dsigma, 1e-12 * sigma);
      EXPECT_NEAR(at[1], syy, 1e-6 * std::abs(syy));
      EXPECT_NEAR(at[0], std::stod(k0) * syy, 1e-6 * std::abs(syy));
      // PNMM: each particle starts from the field at its own centroid (1e-6: what the
      // stiff penalty's compliance adds over the stage).
      const auto& z = stiff.model->pnmm;
      double worst = 0;
      for (Id p = 0; p < z.particles.size(); ++p) {
        const double field = -rho_g * (H - z.particles.centroid[p].y());
        worst = std::max({worst, std::abs(z.stress[p][1] - field), std::abs(z.stress[p][0] - std::stod(k0) * field)});
      }
      if (std::string(pnmm) == "1") {
        ASSERT_GT(z.particles.size(), 500);
        EXPECT_LT(worst, 1e-6 * rho_g * H);
      }
    }
  auto scene = io::load_deck(deck, {}, {});
  scene.gravity = Vec2(1, -9.81);
  try {
    (void)coupling::build_model(scene, {});
    ADD_FAILURE() << "tilted gravity with a lithostatic stress was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 19);
    EXPECT_NE(std::string(e.what()).find("needs gravity pointing down -y"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nmmkit::testing
