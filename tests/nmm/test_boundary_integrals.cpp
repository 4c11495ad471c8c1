#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "nmm/boundary_integrals.hpp"

using namespace nmmkit;
using namespace nmmkit::nmm;

namespace {

// Element 0 of the unit square: (0,0), (1,0), (1,1); w0 = 1 - x, w1 = x - y, w2 = y.
// Its bottom edge (0,0) → (1,0) has the material on the left (outward normal (0, -1)).
const Vec2 kA(0, 0), kB(1, 0);
const double kT = 0.5;

}  // namespace

TEST(BoundaryIntegrals, UniformTractionSumsToForce) {
  const auto cut = test::two_triangle_square();
  const CoverSpace space(cut);
  const Vec2 tau(2e6, -3e6);
  const auto uniform = [&](const Vec2&) { return tau; };
  const Vector6d f = segment_load(space, 0, kA, kB, uniform, kT);
  EXPECT_NEAR(f[0] + f[2] + f[4], tau.x() * kT, 1e-9);
  EXPECT_NEAR(f[1] + f[3] + f[5], tau.y() * kT, 1e-9);
  // Half to each end cover, nothing to node 2 (w2 = 0 on the edge).
  EXPECT_NEAR(f[0], tau.x() * kT / 2, 1e-9);
  EXPECT_NEAR(f[3], tau.y() * kT / 2, 1e-9);
  EXPECT_NEAR(f[4], 0, 1e-9);
  // Any segment, here a slanted one inside element 1, sums to τ L t.
  const Vec2 a(0.1, 0.3), b(0.4, 0.9);
  const Vector6d g = segment_load(space, 1, a, b, uniform, kT);
  EXPECT_NEAR(g[1] + g[3] + g[5], tau.y() * (b - a).norm() * kT, 1e-8);
}

TEST(BoundaryIntegrals, CubicTractionIsExact) {
  const auto cut = test::two_triangle_square();
  const CoverSpace space(cut);
  // τx = x³ on the bottom edge: ∫(1-x) x³ = 1/20 and ∫ x · x³ = 1/5.
  const auto cubic = [](const Vec2& x) { return Vec2(x.x() * x.x() * x.x(), 0); };
  const Vector6d f = segment_load(space, 0, kA, kB, cubic, kT);
  EXPECT_NEAR(f[0], kT / 20, 1e-15);
  EXPECT_NEAR(f[2], kT / 5, 1e-15);
  EXPECT_EQ(f[1], 0);
}

TEST(BoundaryIntegrals, PenaltyMatchesHandIntegral) {
  const auto cut = test::two_triangle_square();
  const CoverSpace space(cut);
  const double k = 1e12;  // Pa/m
  // Whole bottom edge: w0, w1 go 1 → 0 and 0 → 1, so k t L/6 [2 1; 1 2] on covers 0, 1.
  const Matrix6d K = segment_penalty(space, 0, kA, kB, k, true, false, kT);
  EXPECT_NEAR(K(0, 0), k * kT / 3, 1e-3);
  EXPECT_NEAR(K(0, 2), k * kT / 6, 1e-3);
  EXPECT_NEAR(K(2, 0), k * kT / 6, 1e-3);
  EXPECT_NEAR(K(2, 2), k * kT / 3, 1e-3);
  EXPECT_EQ(K(4, 4), 0);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(K(1, i) + K(3, i) + K(5, i), 0);  // y not fixed

  // A part of the edge, a = (0.2, 0) → b = (0.7, 0): L = 0.5, weights (0.8, 0.2, 0) and
  // (0.3, 0.7, 0); ∫ w_j w_k = L/6 (2 wa_j wa_k + wa_j wb_k + wb_j wa_k + 2 wb_j wb_k).
  const Vec2 a(0.2, 0), b(0.7, 0);
  const Matrix6d P = segment_penalty(space, 0, a, b, k, true, true, kT);
  const double wa[3] = {0.8, 0.2, 0}, wb[3] = {0.3, 0.7, 0};
  for (int j = 0; j < 3; ++j)
    for (int l = 0; l < 3; ++l) {
      const double exact = k * kT * 0.5 / 6 *
                           (2 * wa[j] * wa[l] + wa[j] * wb[l] + wb[j] * wa[l] + 2 * wb[j] * wb[l]);
      EXPECT_NEAR(P(2 * j, 2 * l), exact, 1e-4);
      EXPECT_NEAR(P(2 * j + 1, 2 * l + 1), exact, 1e-4);
      EXPECT_EQ(P(2 * j, 2 * l + 1), 0);
    }
}

TEST(BoundaryIntegrals, PenaltyRhsOfConstantDisplacementIsPenaltyTimesIt) {
  // For constant ū, ∫ k w_j ū = Σ_k (∫ k w_j w_k) ū: rhs = K · (ū at every cover).
  const auto cut = test::split_triangle();
  const CoverSpace space(cut);
  const double k = 3e11;
  const Vec2 a(0.3, 0.1), b(1.2, 0.4), ubar(1e-3, -4e-3);
  const Vector6d r = segment_penalty_rhs(space, 0, a, b, k, true, true,
                                         [&](const Vec2&) { return ubar; }, kT);
  const Matrix6d K = segment_penalty(space, 0, a, b, k, true, true, kT);
  Vector6d d;
  for (int c = 0; c < 3; ++c) d.segment<2>(2 * c) = ubar;
  EXPECT_LT((r - K * d).norm(), 1e-12 * r.norm());
  // Only y fixed: no x part.
  const Vector6d ry = segment_penalty_rhs(space, 0, a, b, k, false, true,
                                          [&](const Vec2&) { return ubar; }, kT);
  EXPECT_EQ(ry[0] + ry[2] + ry[4], 0);
  const double exact = k * kT * ubar.y() * (b - a).norm();
  EXPECT_NEAR(ry[1] + ry[3] + ry[5], exact, 1e-14 * std::abs(exact));
}

TEST(BoundaryIntegrals, DashpotResistsNormalAndShearVelocity) {
  const auto cut = test::split_triangle();
  const CoverSpace space(cut);
  // Edge 1 → 2 of the triangle, (2,0) → (0.5,1.5): material on its left.
  const Vec2 a(2, 0), b(0.5, 1.5);
  const double L = (b - a).norm(), cn = 2700 * 5000, cs = 2700 * 3000;  // ρ c_p, ρ c_s
  const Matrix6d C = segment_dashpot(space, 0, a, b, cn, cs, kT);
  EXPECT_EQ((C - C.transpose()).norm(), 0.0);
  const Vec2 s = (b - a) / L, n(s.y(), -s.x());
  EXPECT_GT(n.x(), 0);  // outward: away from node 0
  // A uniform velocity v: total force t L (c_n (n·v) n + c_s (s·v) s).
  const Vec2 v(0.3, -0.7);
  Vector6d vd;
  for (int c = 0; c < 3; ++c) vd.segment<2>(2 * c) = v;
  const Vector6d f = C * vd;
  const Vec2 total = f.segment<2>(0) + f.segment<2>(2) + f.segment<2>(4);
  const Vec2 exact = kT * L * (cn * n.dot(v) * n + cs * s.dot(v) * s);
  EXPECT_NEAR((total - exact).norm(), 0, 1e-9 * exact.norm());
  EXPECT_NEAR(f.segment<2>(0).norm(), 0, 1e-9 * exact.norm());  // w0 = 0 on this edge
}
