// Interface kinematics, terms and the Mohr-Coulomb law on the hand-built strips.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "nmm/interface.hpp"
#include "nmm/sparse_assembler.hpp"
#include "strips.hpp"

using namespace nmmkit;
using namespace nmmkit::nmm;

namespace {

constexpr double kT = 0.5;  // thickness (m)
const double kTan30 = std::tan(M_PI / 6);

InterfaceLaw joint_law(bool bonded = true) {
  InterfaceLaw law;
  law.kn = 1e10;
  law.ks = 1e9;
  law.friction_deg = 30;
  law.cohesion = 1e5;
  law.tensile = 2e5;
  law.bonded_until_failure = bonded;
  return law;
}

/// Every cover above the joint (6..11 in full_strip) displaced by v, those below fixed.
Eigen::VectorXd upper_moved(const CoverSpace& space, const Vec2& v) {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(space.n_dofs());
  for (Id c = 6; c < 12; ++c) d.segment<2>(2 * c) = v;
  return d;
}

/// Σ over B's three covers of the force, along direction e (N); A gets the opposite.
double force_on_b(const Vector12d& f, const Vec2& e) {
  double sum = 0;
  for (int k = 0; k < 3; ++k) sum += f.segment<2>(6 + 2 * k).dot(e);
  return sum;
}
double force_on_a(const Vector12d& f, const Vec2& e) {
  double sum = 0;
  for (int k = 0; k < 3; ++k) sum += f.segment<2>(2 * k).dot(e);
  return sum;
}

InterfaceState all(InterfaceState::Mode m) {
  InterfaceState s;
  s.mode = {m, m};
  return s;
}

class Strip : public ::testing::Test {
 protected:
  geometry::CutResult cut = test::full_strip();
  CoverSpace space{cut};
  std::vector<InterfacePiece> pieces = pair_joint_faces(cut);
};

}  // namespace

TEST_F(Strip, RigidMotionAndLinearFieldsGiveNoJump) {
  ASSERT_EQ(pieces.size(), 4u);
  // Any linear field u(x) = c + G x with every cover of node n at u(x_n): translation,
  // rotation, strain; both sides carry the same field, so the jump is zero.
  Eigen::Matrix2d G;
  G << 1e-3, -2e-3, 3e-3, -0.5e-3;
  const Vec2 c(0.7, -0.3);
  Eigen::VectorXd d(space.n_dofs());
  for (Id k = 0; k < 12; ++k) d.segment<2>(2 * k) = c + G * cut.mesh.nodes[k % 6];
  const InterfaceLaw law = joint_law();
  for (const auto& p : pieces) {
    for (const Vec2& x : interface_gauss_points(p)) {
      const InterfaceJump j = interface_jump(space, p, x, d);
      EXPECT_NEAR(j.normal, 0, 1e-15);
      EXPECT_NEAR(j.shear, 0, 1e-15);
      EXPECT_NEAR((jump_matrix(space, p, x) * gather(space, p, d)).norm(), 0, 1e-15);
    }
    const InterfaceTangent t = interface_terms(space, p, law, all(InterfaceState::Stick), d, kT);
    EXPECT_NEAR(t.force.norm(), 0, 1e-3);  // kn · 1e-15 m · L t ~ 1e-6 N scale of rounding
    InterfaceState trial;
    EXPECT_EQ(update_state(space, p, law, InterfaceState{}, d, trial), 0);
    EXPECT_EQ(trial.mode[0], InterfaceState::Stick);
  }
}

TEST_F(Strip, JumpMatrixMatchesDisplacementDifference) {
  Eigen::VectorXd d = Eigen::VectorXd::Random(space.n_dofs()) * 1e-3;
  for (const auto& p : pieces) {
    const InterfaceFrame f = interface_frame(p);
    for (const Vec2& x : interface_gauss_points(p)) {
      const Vec2 delta = jump_matrix(space, p, x) * gather(space, p, d);
      const Vec2 direct = space.displacement(p.element_b, x, d) - space.displacement(p.element_a, x, d);
      EXPECT_NEAR((delta - direct).norm(), 0, 1e-17);
      const InterfaceJump j = interface_jump(space, p, x, d);
      EXPECT_NEAR(j.normal, f.n.dot(delta), 1e-17);
      EXPECT_NEAR(j.shear, f.s.dot(delta), 1e-17);
    }
  }
}

TEST_F(Strip, StiffnessIsSymmetricPositiveSemiDefinite) {
  const InterfaceLaw law = joint_law();
  const Eigen::VectorXd d = Eigen::VectorXd::Random(space.n_dofs()) * 1e-4;
  for (const auto& p : pieces)
    for (auto m : {InterfaceState::Open, InterfaceState::Stick, InterfaceState::Slide}) {
      const Matrix12d K = interface_terms(space, p, law, all(m), d, kT).stiffness;
      EXPECT_EQ((K - K.transpose()).norm(), 0.0);
      const Eigen::SelfAdjointEigenSolver<Matrix12d> eig(K);
      const double scale = std::max(1.0, eig.eigenvalues().cwiseAbs().maxCoeff());
      EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-12 * scale) << "mode " << m;
      if (m == InterfaceState::Open) {
        EXPECT_EQ(K.norm(), 0.0);
      }
      // Rigid translations of both sides are in the null space.
      Vector12d r;
      for (int k = 0; k < 6; ++k) r.segment<2>(2 * k) = Vec2(0.3, -1.1);
      EXPECT_NEAR((K * r).norm(), 0, 1e-12 * scale);
    }
}

TEST_F(Strip, UniformOpeningCarriesNoForceAndUniformClosureCarriesKnDnLt) {
  const InterfaceLaw law = joint_law();
  for (double gap : {1e-4, -1e-5}) {
    const Eigen::VectorXd d = upper_moved(space, Vec2(0, gap));
    for (const auto& p : pieces) {
      const InterfaceFrame f = interface_frame(p);
      InterfaceState trial;
      update_state(space, p, law, InterfaceState{}, d, trial);
      for (int g = 0; g < 2; ++g) {
        EXPECT_NEAR(interface_jump(space, p, interface_gauss_points(p)[g], d).normal, gap, 1e-18);
        EXPECT_EQ(trial.mode[g], gap > 0 ? InterfaceState::Open : InterfaceState::Stick);
      }
      const InterfaceTangent t = interface_terms(space, p, law, trial, d, kT);
      const double expected = gap > 0 ? 0.0 : law.kn * gap * f.length * kT;
      // f = t ∫ Nᵀ σn n: B's covers get σn L t along n (tension positive), A's the opposite.
      EXPECT_NEAR(force_on_b(t.force, f.n), expected, 1e-9 * std::abs(law.kn * gap * kT));
      EXPECT_NEAR(force_on_a(t.force, f.n), -expected, 1e-9 * std::abs(law.kn * gap * kT));
      EXPECT_NEAR(force_on_b(t.force, f.s), 0, 1e-9);
      if (gap > 0) {
        EXPECT_EQ(t.force.norm(), 0.0);
      }
      // The same force from the stiffness: f = K d_e + g, g = 0 with no slip.
      EXPECT_NEAR((t.stiffness * gather(space, p, d) + t.load - t.force).norm(), 0,
                  1e-9 * std::max(1.0, t.force.norm()));
      EXPECT_EQ(t.load.norm(), 0.0);
    }
  }
}

TEST_F(Strip, ShearSticksBelowAndSlidesAtMohrCoulomb) {
  // Compression σn = kn · gap = -1e5 Pa; τmax = c - σn tanφ.
  const double gap = -1e-5;
  const double sigma = 1e10 * gap;
  for (bool bonded : {false, true}) {
    const InterfaceLaw law = joint_law(bonded);
    const double peak = law.cohesion - sigma * kTan30;
    const double residual = bonded ? -sigma * kTan30 : peak;
    // δs = -dx for every piece (s = ∓x for A below/above, δ = ±(dx, gap)).
    for (double dx : {-0.5 * peak / law.ks, -4 * peak / law.ks, 4 * peak / law.ks}) {
      const Eigen::VectorXd d = upper_moved(space, Vec2(dx, gap));
      const double ds = -dx;
      const bool slides = std::abs(law.ks * ds) > peak;
      for (const auto& p : pieces) {
        const InterfaceFrame f = interface_frame(p);
        InterfaceState trial;
        const int changed = update_state(space, p, law, InterfaceState{}, d, trial);
        EXPECT_EQ(changed, slides ? 2 : 0);
        for (int g = 0; g < 2; ++g) {
          EXPECT_NEAR(interface_jump(space, p, interface_gauss_points(p)[g], d).shear, ds, 1e-18);
          EXPECT_EQ(trial.mode[g], slides ? InterfaceState::Slide : InterfaceState::Stick);
          EXPECT_EQ(trial.failed[g], slides);
        }
        const InterfaceTangent t = interface_terms(space, p, law, trial, d, kT);
        const double tau = slides ? std::copysign(residual, ds) : law.ks * ds;
        EXPECT_NEAR(force_on_b(t.force, f.s), tau * f.length * kT, 1e-9 * peak * kT);
        EXPECT_NEAR(force_on_a(t.force, f.s), -tau * f.length * kT, 1e-9 * peak * kT);
        EXPECT_NEAR(force_on_b(t.force, f.n), sigma * f.length * kT, 1e-9 * peak * kT);
        for (int g = 0; g < 2; ++g) {
          EXPECT_NEAR(t.shear_stress[g], tau, 1e-9 * peak);
          EXPECT_NEAR(t.normal_stress[g], sigma, 1e-9 * peak);
        }
        // Slide: the tangent has only the normal term, the Coulomb force is the load.
        const Vector12d de = gather(space, p, d);
        EXPECT_NEAR((t.stiffness * de + t.load - t.force).norm(), 0, 1e-9 * t.force.norm());
        if (slides) {
          EXPECT_NEAR(force_on_b(t.load, f.s), tau * f.length * kT, 1e-9 * peak * kT);
          EXPECT_NEAR(force_on_b(t.stiffness * de, f.s), 0, 1e-9 * peak * kT);
        }
      }
    }
  }
}

TEST(InterfaceLaw, ModesFlipAtTheThresholds) {
  const double r = 1e-12;  // relative step either side of a threshold
  for (bool bonded : {false, true}) {
    const InterfaceLaw law = joint_law(bonded);
    // Tension cut-off at σn = T.
    const double dn_t = law.tensile / law.kn;
    EXPECT_EQ(update_point(law, 0, false, dn_t * (1 + r), 0).mode, InterfaceState::Open);
    EXPECT_EQ(update_point(law, 0, false, dn_t * (1 - r), 0).mode, InterfaceState::Stick);
    EXPECT_TRUE(update_point(law, 0, false, dn_t * (1 + r), 0).failed);
    // Once failed, a bonded law has T = 0: any opening opens it.
    EXPECT_EQ(update_point(law, 0, true, dn_t * 0.5, 0).mode,
              bonded ? InterfaceState::Open : InterfaceState::Stick);
    // Shear at τ = c - σn tanφ, both directions, in compression and in bonded tension.
    for (double dn : {-2e-5, 0.0, 0.5 * dn_t}) {
      const double sigma = law.kn * dn;
      const double peak = law.cohesion - sigma * kTan30;
      for (double sign : {1.0, -1.0}) {
        const double ds = sign * peak / law.ks;
        EXPECT_EQ(update_point(law, 0, false, dn, ds * (1 - r)).mode, InterfaceState::Stick) << dn;
        EXPECT_EQ(update_point(law, 0, false, dn, ds * (1 + r)).mode, InterfaceState::Slide) << dn;
        // The same threshold about a committed slip s_p: τ = ks (δs - s_p).
        const double sp = 3e-4;
        EXPECT_EQ(update_point(law, sp, false, dn, sp + ds * (1 - r)).mode, InterfaceState::Stick);
        EXPECT_EQ(update_point(law, sp, false, dn, sp + ds * (1 + r)).mode, InterfaceState::Slide);
      }
      // Failed and bonded: only friction remains.
      const double residual = bonded ? std::max(0.0, -sigma * kTan30) : peak;
      if (bonded && dn > 0) {
        EXPECT_EQ(update_point(law, 0, true, dn, 0).mode, InterfaceState::Open);
      } else if (residual > 0) {
        EXPECT_EQ(update_point(law, 0, true, dn, residual / law.ks * (1 - r)).mode, InterfaceState::Stick);
        EXPECT_EQ(update_point(law, 0, true, dn, residual / law.ks * (1 + r)).mode, InterfaceState::Slide);
      } else {
        EXPECT_EQ(update_point(law, 0, true, dn, 1e-12).mode, InterfaceState::Slide);
      }
    }
  }
}

TEST(InterfaceLaw, SlidingPointKeepsItsSlipAndOpeningResetsIt) {
  const InterfaceLaw law = joint_law(false);
  const double dn = -1e-5, sigma = law.kn * dn;
  const double peak = law.cohesion - sigma * kTan30;
  // Slide far: the slip makes the spring carry exactly τmax.
  const double ds1 = 10 * peak / law.ks;
  const PointUpdate s1 = update_point(law, 0, false, dn, ds1);
  ASSERT_EQ(s1.mode, InterfaceState::Slide);
  EXPECT_NEAR(law.ks * (ds1 - s1.shear_slip), peak, 1e-9 * peak);
  // Back off by half the elastic range: sticks again with τ = τmax / 2.
  const double ds2 = ds1 - 0.5 * peak / law.ks;
  const PointUpdate s2 = update_point(law, s1.shear_slip, s1.failed, dn, ds2);
  EXPECT_EQ(s2.mode, InterfaceState::Stick);
  EXPECT_EQ(s2.shear_slip, s1.shear_slip);
  EXPECT_NEAR(law.ks * (ds2 - s2.shear_slip), 0.5 * peak, 1e-9 * peak);
  // Reverse past -τmax: slides the other way.
  const double ds3 = s1.shear_slip - 1.5 * peak / law.ks;
  const PointUpdate s3 = update_point(law, s2.shear_slip, s2.failed, dn, ds3);
  EXPECT_EQ(s3.mode, InterfaceState::Slide);
  EXPECT_NEAR(law.ks * (ds3 - s3.shear_slip), -peak, 1e-9 * peak);
  // Open at some slip, close again where it opened: no shear stress.
  const PointUpdate o = update_point(law, s3.shear_slip, s3.failed, 1e-3, 0.02);
  EXPECT_EQ(o.mode, InterfaceState::Open);
  EXPECT_EQ(o.shear_slip, 0.02);
  const PointUpdate c = update_point(law, o.shear_slip, o.failed, dn, 0.02);
  EXPECT_EQ(c.mode, InterfaceState::Stick);
  EXPECT_EQ(law.ks * (0.02 - c.shear_slip), 0.0);
}

TEST_F(Strip, OpenCloseIterationCountsChangesAndTrialsDoNotAccumulate) {
  const InterfaceLaw law = joint_law(false);
  const std::vector<InterfaceLaw> laws{law};
  const std::vector<InterfaceState> committed(pieces.size());
  std::vector<InterfaceState> trial = committed;
  const int n_points = 2 * static_cast<int>(pieces.size());
  // Open (tension past T), then back in contact (stick), then sliding.
  const double dn_open = 2 * law.tensile / law.kn, gap = -1e-5;
  const double slide = 10 * (law.cohesion - law.kn * gap * kTan30) / law.ks;
  EXPECT_EQ(update_states(space, pieces, laws, committed, upper_moved(space, {0, dn_open}), trial), n_points);
  for (const auto& s : trial) EXPECT_EQ(s.mode[0], InterfaceState::Open);
  EXPECT_EQ(update_states(space, pieces, laws, committed, upper_moved(space, {0, gap}), trial), n_points);
  for (const auto& s : trial) EXPECT_EQ(s.mode[1], InterfaceState::Stick);
  EXPECT_EQ(update_states(space, pieces, laws, committed, upper_moved(space, {-slide, gap}), trial), n_points);
  for (const auto& s : trial) EXPECT_EQ(s.mode[0], InterfaceState::Slide);
  // The same displacement again: nothing changes, and the slip is the same (it is
  // computed from the committed state, not from the previous trial).
  const auto before = trial;
  EXPECT_EQ(update_states(space, pieces, laws, committed, upper_moved(space, {-slide, gap}), trial), 0);
  for (std::size_t i = 0; i < trial.size(); ++i)
    for (int g = 0; g < 2; ++g) EXPECT_EQ(trial[i].shear_slip[g], before[i].shear_slip[g]);
  // Size mismatch and a curve without a law.
  std::vector<InterfaceState> short_trial(1);
  EXPECT_THROW(update_states(space, pieces, laws, committed, upper_moved(space, {0, 0}), short_trial),
               std::invalid_argument);
  EXPECT_THROW(update_states(space, pieces, {}, committed, upper_moved(space, {0, 0}), trial),
               std::invalid_argument);
}

// Implicit friction: a sliding point's τ is the one update_state found at the trial
// displacement, τ = τmax(σn(trial)), and interface_terms uses it at any other d (the
// stepper assembles at the step's start). Closing the joint further (more compression)
// raises τ by −Δσn tanφ: counted as a traction change, not a mode change; a change
// below kTractionTolerance is not.
TEST_F(Strip, SlidingTractionIsTheTrialsAndChangesAreCounted) {
  const InterfaceLaw law = joint_law(false);
  const std::vector<InterfaceLaw> laws{law};
  const std::vector<InterfaceState> committed(pieces.size());
  std::vector<InterfaceState> trial = committed;
  const int n_points = 2 * static_cast<int>(pieces.size());
  const double gap1 = -1e-5, gap2 = -2e-5;
  const double peak2 = law.cohesion - law.kn * gap2 * kTan30;
  const double dx = -10 * peak2 / law.ks;  // slides at both gaps; δs = -dx > 0
  int tractions = 0;
  EXPECT_EQ(update_states(space, pieces, laws, committed, upper_moved(space, {dx, gap1}), trial, &tractions),
            n_points);
  EXPECT_EQ(tractions, 0);  // mode changes are not traction changes
  const double tau1 = law.cohesion - law.kn * gap1 * kTan30;
  for (const auto& st : trial)
    for (int g = 0; g < 2; ++g) {
      EXPECT_EQ(st.mode[g], InterfaceState::Slide);
      EXPECT_NEAR(st.slide_tau[g], tau1, 1e-9 * tau1);
    }
  // The same modes at a larger compression: only τ changes.
  EXPECT_EQ(update_states(space, pieces, laws, committed, upper_moved(space, {dx, gap2}), trial, &tractions), 0);
  EXPECT_EQ(tractions, n_points);
  // Assembled at the start-of-step displacement (no compression at all), the Coulomb
  // load is still the trial's τ.
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const InterfaceTangent t = interface_terms(space, pieces[i], law, trial[i], upper_moved(space, {0, 0}), kT);
    for (int g = 0; g < 2; ++g) EXPECT_NEAR(t.shear_stress[g], peak2, 1e-9 * peak2);
  }
  // A change of τ by 1e-4 of itself is below the tolerance.
  tractions = 0;
  const double gap3 = gap2 * (1 + 1e-4 * peak2 / (peak2 - law.cohesion));
  EXPECT_EQ(update_states(space, pieces, laws, committed, upper_moved(space, {dx, gap3}), trial, &tractions), 0);
  EXPECT_EQ(tractions, 0);
  EXPECT_TRUE(traction_changed(1.0, 0.998));
  EXPECT_FALSE(traction_changed(1.0, 0.9995));
  EXPECT_FALSE(traction_changed(0.0, 0.0));
}

TEST_F(Strip, CrackHasNormalContactOnly) {
  const InterfaceLaw crack = crack_law(1e10);
  EXPECT_EQ(crack.tensile, 0.0);
  EXPECT_EQ(crack.cohesion, 0.0);
  EXPECT_EQ(update_point(crack, 0, false, 1e-15, 0).mode, InterfaceState::Open);
  EXPECT_EQ(update_point(crack, 0, false, 0, 0).mode, InterfaceState::Stick);
  // Closed and sheared a lot: no shear force, only the normal contact.
  const Eigen::VectorXd d = upper_moved(space, Vec2(1e-2, -1e-6));
  for (const auto& p : pieces) {
    InterfaceState trial;
    update_state(space, p, crack, InterfaceState{}, d, trial);
    EXPECT_EQ(trial.mode[0], InterfaceState::Stick);
    const InterfaceFrame f = interface_frame(p);
    const InterfaceTangent t = interface_terms(space, p, crack, trial, d, kT);
    EXPECT_NEAR(force_on_b(t.force, f.s), 0, 1e-9);
    EXPECT_NEAR(force_on_b(t.force, f.n), -1e10 * 1e-6 * f.length * kT, 1e-6);
  }
  // With ks and friction: Coulomb friction once closed, no cohesion.
  const InterfaceLaw friction = crack_law(1e10, 1e9, 30);
  for (const auto& p : pieces) {
    InterfaceState trial;
    update_state(space, p, friction, InterfaceState{}, d, trial);
    EXPECT_EQ(trial.mode[0], InterfaceState::Slide);
    const InterfaceTangent t = interface_terms(space, p, friction, trial, d, kT);
    const InterfaceFrame f = interface_frame(p);
    EXPECT_NEAR(std::abs(force_on_b(t.force, f.s)), 1e4 * kTan30 * f.length * kT, 1e-6);
  }
  EXPECT_THROW(interface_terms(space, pieces[0], crack_law(0), InterfaceState{}, d, kT),
               std::invalid_argument);
}

TEST(InterfaceAssembly, SharedCoversAssembleThroughDofSets) {
  // partial_strip: A and B share the covers of nodes 1 and 4 (each appears twice in the
  // 12 dofs); the assembled matrix times d must equal the sum of the local products.
  const auto cut = test::partial_strip();
  const CoverSpace space(cut);
  const auto pieces = pair_joint_faces(cut);
  ASSERT_EQ(pieces.size(), 2u);
  DofSets sets;
  for (Id e = 0; e < space.n_elements(); ++e) sets.add(space.dofs(e));
  const Id first = add_interface_dof_sets(space, pieces, sets);
  EXPECT_EQ(first, space.n_elements());
  SparseAssembler assembler(space.n_dofs(), sets);
  const Eigen::VectorXd d = Eigen::VectorXd::Random(space.n_dofs()) * 1e-4;
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(space.n_dofs());
  const InterfaceLaw law = joint_law();
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Matrix12d K = interface_terms(space, pieces[i], law, InterfaceState{}, d, kT).stiffness;
    assembler.add(first + static_cast<Id>(i), K);
    const Vector12d local = K * gather(space, pieces[i], d);
    const auto dofs = interface_dofs(space, pieces[i]);
    for (int k = 0; k < 12; ++k) expected[dofs[k]] += local[k];
  }
  const Eigen::VectorXd got = assembler.matrix() * d;
  EXPECT_NEAR((got - expected).norm(), 0, 1e-9 * expected.norm());
  EXPECT_GT(expected.norm(), 0);
}
