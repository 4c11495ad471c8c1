// The cracks' fracture energy (nmm/cohesive_law.hpp): the softening law at one point and
// the explicit interface force of a strip's crack pieces that carry it.
#include <gtest/gtest.h>

#include <cmath>

#include "nmm/cohesive_law.hpp"
#include "nmm/interface.hpp"
#include "strips.hpp"

using namespace nmmkit;
using namespace nmmkit::nmm;

namespace {

constexpr double kTensile = 10e6;  // Pa
constexpr double kKn = 1e13;       // Pa/m: δ0 = 1 µm
constexpr double kGf = 200;        // J/m²: δc = 2 G_f / T = 40 µm

/// ∫ σ dδ along a path of openings (trapezoid rule, n steps per leg) through the law,
/// from the state δmax = 0: the work done on the point (J/m²).
double work_along(const std::vector<double>& legs, int n, double& dmax, double tensile = kTensile, double kn = kKn,
                  double gf = kGf) {
  double work = 0, d = 0, s = 0;
  for (double target : legs) {
    const double start = d;  // n equal sub-steps from the leg's start
    for (int i = 1; i <= n; ++i) {
      const double d1 = start + (target - start) * i / n;
      const double s1 = cohesive_point(tensile, kn, gf, d1, dmax).traction;
      work += 0.5 * (s + s1) * (d1 - d);
      d = d1, s = s1;
    }
  }
  return work;
}

}  // namespace

// Opening monotonically to twice δc takes G_f: the envelope's area. The trapezoid rule
// is exact on each linear piece; the kinks at δ0 and δc fall inside one sub-step each,
// an error below (peak × sub-step) = 10e6 × 8e-9 = 0.08 J/m²: hence 0.1 J/m² (5e-4).
TEST(CohesiveLaw, OpeningToTheCriticalOpeningTakesTheFractureEnergy) {
  EXPECT_DOUBLE_EQ(cohesive_critical_separation(kTensile, kKn, kGf), 2 * kGf / kTensile);
  double dmax = 0;
  const double work = work_along({2 * 40e-6}, 10000, dmax);
  EXPECT_NEAR(work, kGf, 0.1);
  EXPECT_DOUBLE_EQ(dmax, 80e-6);
  // Fully open: no traction, no energy stored, all of G_f dissipated (exact).
  const CohesivePoint p = cohesive_point(kTensile, kKn, kGf, 60e-6, dmax);
  EXPECT_EQ(p.traction, 0.0);
  EXPECT_EQ(p.stored, 0.0);
  EXPECT_DOUBLE_EQ(p.dissipated, kGf);
}

// The peak is T at δ0 = T / kn, and the envelope falls linearly to δc: the closed form
// at three points, to rounding.
TEST(CohesiveLaw, TheEnvelopeRisesWithTheContactStiffnessThenSoftensLinearly) {
  double dmax = 0;
  EXPECT_NEAR(cohesive_point(kTensile, kKn, kGf, 0.5e-6, dmax).traction, 5e6, 1e-6);
  EXPECT_NEAR(cohesive_point(kTensile, kKn, kGf, 1e-6, dmax).traction, kTensile, 1e-6);
  // On the rise nothing is dissipated: it is a spring.
  EXPECT_NEAR(cohesive_point(kTensile, kKn, kGf, 1e-6, dmax).dissipated, 0.0, 1e-12);
  const double d0 = 1e-6, dc = 40e-6;
  const double d = 20e-6;
  const CohesivePoint p = cohesive_point(kTensile, kKn, kGf, d, dmax);
  EXPECT_NEAR(p.traction, kTensile * (dc - d) / (dc - d0), 1e-6);
  // Dissipated: the area under the envelope to δ less the unloading triangle.
  const double area = 0.5 * kTensile * d0 + 0.5 * (kTensile + p.traction) * (d - d0);
  EXPECT_NEAR(p.dissipated, area - 0.5 * p.traction * d, 1e-9);
  EXPECT_NEAR(p.stored, 0.5 * p.traction * d, 1e-9);
}

// Unloading runs back along the secant to the origin and reloading along it again: a
// cycle inside the envelope does no net work and dissipates nothing more; then opening
// on to δc completes G_f. Closing (δ ≤ 0) leaves the damage as it was.
TEST(CohesiveLaw, UnloadingAndReloadingFollowTheSecantAndDissipateNothing) {
  double dmax = 0;
  const double w1 = work_along({20e-6}, 4000, dmax);
  const double W1 = cohesive_point(kTensile, kKn, kGf, 20e-6, dmax).dissipated;
  const double stored1 = cohesive_point(kTensile, kKn, kGf, 20e-6, dmax).stored;
  EXPECT_NEAR(w1, W1 + stored1, 0.05);  // the work done = dissipated + stored
  // A cycle 20 → 5 → 0 → −3 (closed) → 0 → 20 µm: back on the secant, no work, no new
  // damage (the legs meet the kink at 0, so the trapezoid rule is exact to rounding).
  double d = 20e-6, s = cohesive_point(kTensile, kKn, kGf, d, dmax).traction, cycle = 0;
  for (double target : {5e-6, 0.0, -3e-6, 0.0, 20e-6}) {
    const double start = d;
    for (int i = 1; i <= 2000; ++i) {
      const double d1 = start + (target - start) * i / 2000;
      const double s1 = cohesive_point(kTensile, kKn, kGf, d1, dmax).traction;
      cycle += 0.5 * (s + s1) * (d1 - d);
      d = d1, s = s1;
    }
  }
  EXPECT_NEAR(cycle, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(dmax, 20e-6);
  EXPECT_DOUBLE_EQ(cohesive_point(kTensile, kKn, kGf, -3e-6, dmax).dissipated, W1);
  EXPECT_EQ(cohesive_point(kTensile, kKn, kGf, -3e-6, dmax).traction, 0.0);
  // On to 2 δc: the rest of G_f.
  double dmax2 = dmax;
  double rest = 0;
  s = cohesive_point(kTensile, kKn, kGf, d, dmax2).traction;
  for (int i = 1; i <= 10000; ++i) {
    const double d1 = 20e-6 + 60e-6 * i / 10000;
    const double s1 = cohesive_point(kTensile, kKn, kGf, d1, dmax2).traction;
    rest += 0.5 * (s + s1) * (d1 - d);
    d = d1, s = s1;
  }
  EXPECT_NEAR(w1 + rest, kGf, 0.1);
}

// A penalty too soft for the strength (T / kn > 2 G_f / T): the peak drops to
// sqrt(2 G_f kn), where the rise alone holds G_f, and the point lets go there; the energy
// is still G_f. Here kn = 1e11: peak sqrt(2 · 200 · 1e11) = 6.32 MPa < 10 MPa.
TEST(CohesiveLaw, ASoftPenaltyLowersThePeakAndKeepsTheFractureEnergy) {
  const double kn = 1e11, peak = std::sqrt(2 * kGf * kn), dc = peak / kn;
  EXPECT_NEAR(cohesive_critical_separation(kTensile, kn, kGf), dc, 1e-18);
  double dmax = 0;
  EXPECT_NEAR(cohesive_point(kTensile, kn, kGf, 0.999 * dc, dmax).traction, 0.999 * peak, 1e-6 * peak);
  EXPECT_EQ(cohesive_point(kTensile, kn, kGf, 1.001 * dc, dmax).traction, 0.0);
  EXPECT_DOUBLE_EQ(cohesive_point(kTensile, kn, kGf, 1.001 * dc, dmax).dissipated, kGf);
  dmax = 0;
  EXPECT_NEAR(work_along({2 * dc}, 20000, dmax, kTensile, kn), kGf, 1e-3 * kGf);
}

// On the strip's crack pieces (interface pieces with the crack law and G_f), the upper
// half moved by a jump of 20 µm: along each piece's normal (opening), along its tangent
// (slip, the faces touching) and at 45° between. The force on B is the law's effective
// traction along the jump, −σ(20 µm) L t in its direction, the energies sum over the
// points with their weights L t / 2, and closing adds only the contact. Without G_f an
// open piece carries nothing.
TEST(CohesiveLaw, ACrackPieceCarriesTheLawsTractionAlongItsJump) {
  const geometry::CutResult cut = test::full_strip();
  const CoverSpace space(cut);
  const std::vector<InterfacePiece> pieces = pair_joint_faces(cut);
  ASSERT_FALSE(pieces.empty());
  InterfaceLaw law = crack_law(kKn);
  law.fracture_energy = kGf;
  law.cohesive_tensile = kTensile;
  const double t = 0.5, size = 20e-6;
  double dmax = 0;
  const CohesivePoint c = cohesive_point(kTensile, kKn, kGf, size, dmax);
  for (const auto& p : pieces) {
    const InterfaceFrame fr = interface_frame(p);
    for (const double angle : {0.0, M_PI / 4, M_PI / 2}) {  // from n towards s
      const Vec2 jump = size * (std::cos(angle) * fr.n + std::sin(angle) * fr.s);
      // The upper covers (6..11) moved: B − A = ±(that motion) on the whole piece.
      Eigen::VectorXd d = Eigen::VectorXd::Zero(space.n_dofs());
      for (Id k = 6; k < 12; ++k) d.segment<2>(2 * k) = jump;
      const Vec2 x0 = interface_gauss_points(p)[0];
      const InterfaceJump j = interface_jump(space, p, x0, d);
      if (std::abs(j.normal - std::cos(angle) * size) + std::abs(j.shear - std::sin(angle) * size) > 1e-3 * size)
        d = -d;  // B below: the opposite motion
      const Eigen::VectorXd v = Eigen::VectorXd::Zero(space.n_dofs());
      InterfaceState state;
      ExplicitTotals totals;
      const Vector12d f = explicit_interface_force(space, p, law, state, d, v, t, 0.0, totals);
      EXPECT_NEAR(state.max_separation[0], size, 1e-18);
      EXPECT_NEAR(state.max_separation[1], size, 1e-18);
      const double scale = c.traction * fr.length * t;
      Vec2 fb(0, 0);
      for (int k = 0; k < 3; ++k) fb += f.segment<2>(6 + 2 * k);
      // The internal force on B is +σ L t along the jump (it pulls B back, R = F − f).
      const Vec2 expected = scale * (std::cos(angle) * fr.n + std::sin(angle) * fr.s);
      EXPECT_NEAR((fb - expected).norm(), 0.0, 1e-9 * scale) << "angle " << angle;
      EXPECT_NEAR(totals.fracture, c.dissipated * fr.length * t, 1e-9 * c.dissipated * fr.length * t);
      EXPECT_NEAR(totals.stored, c.stored * fr.length * t, 1e-9 * c.stored * fr.length * t);
      // The brittle crack: no force once open; slip along closed faces carries nothing
      // either (crack_law has no shear without friction) but the contact of a rounding
      // closure (cos 90° × 20 µm = 1e-21 m: kn × that × L t, 1e-8 N).
      InterfaceState brittle;
      ExplicitTotals none;
      EXPECT_NEAR(explicit_interface_force(space, p, crack_law(kKn), brittle, d, v, t, 0.0, none).norm(), 0.0, 1e-7);
      EXPECT_EQ(none.fracture, 0.0);
    }
    // Closed by 1 µm and slipped 20 µm: the contact's −kn δn on the normal, the cohesion's
    // σ(20 µm) on the slip (the separation counts no closing).
    const Vec2 jump = -1e-6 * fr.n + size * fr.s;
    Eigen::VectorXd d = Eigen::VectorXd::Zero(space.n_dofs());
    for (Id k = 6; k < 12; ++k) d.segment<2>(2 * k) = jump;
    if (interface_jump(space, p, interface_gauss_points(p)[0], d).normal > 0) d = -d;
    InterfaceState state;
    ExplicitTotals totals;
    const Vector12d f = explicit_interface_force(space, p, law, state, d, Eigen::VectorXd::Zero(space.n_dofs()), t, 0.0, totals);
    Vec2 fb(0, 0);
    for (int k = 0; k < 3; ++k) fb += f.segment<2>(6 + 2 * k);
    EXPECT_NEAR(fb.dot(fr.n), -kKn * 1e-6 * fr.length * t, 1e-9 * kKn * 1e-6 * fr.length * t);
    EXPECT_NEAR(fb.dot(fr.s), c.traction * fr.length * t, 1e-9 * c.traction * fr.length * t);
  }
}
