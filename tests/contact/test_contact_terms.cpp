// Contact kinematics, terms and states (pnmm/contact.hpp) on two hand-built square
// blocks: A = [0, 1]² (elements 0, 1; covers 0..3), B = [1.5, 2.5] × [0, 1] (elements
// 2, 3; covers 4..7).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "contact_fixtures.hpp"
#include "nmm/cover_space.hpp"
#include "pnmm/contact.hpp"

namespace nmmkit::pnmm {
namespace {

using nmm::InterfaceState;
constexpr double kTan30 = 0.57735026918962576451;

nmm::InterfaceLaw contact_law() { return nmm::crack_law(1e10, 1e9, 30); }

class TwoBlocks : public ::testing::Test {
 protected:
  geometry::CutResult cut = test::square_blocks({{0, 0}, {1.5, 0}}, 1.0);
  nmm::CoverSpace space{cut};
  std::mt19937 rng{2024};

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  Vec2 random_vec(double scale) { return {uniform(-scale, scale), uniform(-scale, scale)}; }
  Eigen::VectorXd random_d(double scale) {
    Eigen::VectorXd d(space.n_dofs());
    for (Id i = 0; i < d.size(); ++i) d[i] = uniform(-scale, scale);
    return d;
  }
  /// d with every cover of block b (covers 4b .. 4b + 3) moved by v added.
  void translate_block(Eigen::VectorXd& d, Id b, const Vec2& v) {
    for (Id c = 4 * b; c < 4 * b + 4; ++c) d.segment<2>(2 * c) += v;
  }
  /// A random point of element e (inside its triangle).
  Vec2 random_point(Id e) {
    const auto& tri = cut.mesh.triangles[cut.elements[e].triangle];
    double a = uniform(0, 1), b = uniform(0, 1);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Vec2 &p0 = cut.mesh.nodes[tri[0]], &p1 = cut.mesh.nodes[tri[1]], &p2 = cut.mesh.nodes[tri[2]];
    return p0 + a * (p1 - p0) + b * (p2 - p0);
  }
  Vec2 current(Id e, const Vec2& x, const Eigen::VectorXd& d) { return x + space.displacement(e, x, d); }

  ContactPoint wall_point(Id e, const Vec2& x, const WallLine& w) {
    ContactPoint c;
    c.element_a = e;
    c.wall = 0;
    c.xa = c.xb = x;
    c.n = -w.normal;
    c.gap0 = w.normal.dot(x - w.point);
    c.area = 0.3;
    return c;
  }
  /// A pair contact made at d = 0 between a point of element ea (block A) and of eb.
  ContactPoint pair_point(Id ea, Id eb, double radii) {
    ContactPoint c;
    c.element_a = ea;
    c.element_b = eb;
    c.xa = random_point(ea);
    c.xb = random_point(eb);
    c.n = (c.xb - c.xa).normalized();
    c.gap0 = (c.xb - c.xa).norm() - radii;
    c.area = 0.2;
    return c;
  }
  WallLine random_wall() {
    WallLine w;
    const double a = uniform(0, 2 * M_PI);
    w.normal = Vec2(std::cos(a), std::sin(a));
    w.point = random_vec(2);
    w.velocity = random_vec(0.1);
    w.friction_deg = 25;
    return w;
  }
};

/// Σ over the three covers of block 0..5 (A) or 6..11 (B) of the 12-vector.
Vec2 sum_a(const nmm::Vector12d& f) { return f.segment<2>(0) + f.segment<2>(2) + f.segment<2>(4); }
Vec2 sum_b(const nmm::Vector12d& f) { return f.segment<2>(6) + f.segment<2>(8) + f.segment<2>(10); }

ContactState state_of(InterfaceState::Mode m, double slip = 0) { return {m, slip}; }

TEST_F(TwoBlocks, WallDeltaNIsTheCurrentSignedDistance) {
  const nmm::InterfaceLaw law = contact_law();
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<WallLine> walls{random_wall()};
    const Id e = trial % 2;
    const ContactPoint c = wall_point(e, random_point(e), walls[0]);
    const double t = uniform(0, 3);
    // A rigid translation of A's covers, then any displacement field.
    Eigen::VectorXd d = Eigen::VectorXd::Zero(space.n_dofs());
    translate_block(d, 0, random_vec(0.5));
    for (const Eigen::VectorXd& dd : {d, Eigen::VectorXd(random_d(0.3))}) {
      const Vec2 x_now = current(e, c.xa, dd);
      const double distance = walls[0].normal.dot(x_now - walls[0].point - walls[0].velocity * t);
      const ContactTerms k = contact_terms(space, c, law, state_of(InterfaceState::Stick), dd, walls, t);
      EXPECT_NEAR(k.dn, distance, 1e-12);
      // δs = s·(v t − u_A): the wall's motion relative to the point along s = (−n_y, n_x).
      const Vec2 s(-c.n.y(), c.n.x());
      EXPECT_NEAR(k.ds, s.dot(walls[0].velocity * t - space.displacement(e, c.xa, dd)), 1e-12);
    }
  }
}

TEST_F(TwoBlocks, PairDeltaNIsTheGapAlongTheNormal) {
  const nmm::InterfaceLaw law = contact_law();
  const std::vector<WallLine> no_walls;
  for (int trial = 0; trial < 200; ++trial) {
    const double radii = uniform(0, 0.5);
    const ContactPoint c = pair_point(trial % 2, 2 + (trial / 2) % 2, radii);
    Eigen::VectorXd d = Eigen::VectorXd::Zero(space.n_dofs());
    translate_block(d, 0, random_vec(0.2));
    for (const Eigen::VectorXd& dd : {d, Eigen::VectorXd(random_d(0.1))}) {
      const Vec2 gap = current(c.element_b, c.xb, dd) - current(c.element_a, c.xa, dd);
      const ContactTerms k = contact_terms(space, c, law, state_of(InterfaceState::Stick), dd, no_walls, 0);
      EXPECT_NEAR(k.dn, c.n.dot(gap) - radii, 1e-12);
      EXPECT_NEAR(k.ds, Vec2(-c.n.y(), c.n.x()).dot(gap - (c.xb - c.xa)), 1e-12);
    }
    // A rigid translation of both blocks leaves the jump unchanged.
    const ContactTerms before = contact_terms(space, c, law, state_of(InterfaceState::Stick), d, no_walls, 0);
    Eigen::VectorXd moved = d;
    const Vec2 v = random_vec(1.0);
    translate_block(moved, 0, v);
    translate_block(moved, 1, v);
    const ContactTerms after = contact_terms(space, c, law, state_of(InterfaceState::Stick), moved, no_walls, 0);
    EXPECT_NEAR(after.dn, before.dn, 1e-14);
    EXPECT_NEAR(after.ds, before.ds, 1e-14);
  }
}

TEST_F(TwoBlocks, ForcesBalanceAndTermsAreConsistent) {
  nmm::InterfaceLaw law = contact_law();
  for (int trial = 0; trial < 300; ++trial) {
    const bool wall = trial % 3 == 0;
    std::vector<WallLine> walls{random_wall()};
    const ContactPoint c = wall ? wall_point(trial % 2, random_point(trial % 2), walls[0])
                                : pair_point(trial % 2, 2 + trial % 2, uniform(0, 0.5));
    const auto mode = static_cast<InterfaceState::Mode>(trial % 3 == 1 ? 1 : (trial / 3) % 3);
    const ContactState st = state_of(mode, uniform(-1e-3, 1e-3));
    const Eigen::VectorXd d = random_d(1e-2);
    const double t = uniform(0, 2);
    const ContactTerms k = contact_terms(space, c, law, st, d, walls, t);
    const auto dofs = contact_dofs(space, c);
    nmm::Vector12d de;
    for (int i = 0; i < 12; ++i) de[i] = d[dofs[i]];

    const double scale = k.force.norm() + (k.stiffness * de).norm() + k.load.norm();
    EXPECT_LE((k.stiffness - k.stiffness.transpose()).norm(), 1e-15 * (k.stiffness.norm() + 1));
    EXPECT_LE((k.force - (k.stiffness * de + k.load)).norm(), 1e-12 * (scale + 1e-300));
    // Momentum: A's and B's covers get opposite forces; the force on the model is the
    // opposite of A's internal forces. A wall contact has nothing on the last 6 dofs.
    const Vec2 fa = sum_a(k.force), fb = sum_b(k.force);
    EXPECT_LE((force_on_model(k, c) + fa).norm(), 1e-12 * (fa.norm() + 1e-300));
    if (wall) {
      EXPECT_EQ(k.force.tail<6>().norm(), 0.0);
      EXPECT_EQ(k.stiffness.rightCols<6>().norm(), 0.0);
      EXPECT_EQ(k.load.tail<6>().norm(), 0.0);
      for (int i = 0; i < 6; ++i) EXPECT_EQ(dofs[6 + i], dofs[i]);
    } else {
      EXPECT_LE((fa + fb).norm(), 1e-12 * (fa.norm() + 1e-300));
    }
    if (mode == InterfaceState::Open) {
      EXPECT_EQ(k.force.norm() + k.stiffness.norm() + k.load.norm(), 0.0);
      EXPECT_EQ(k.sigma_n, 0.0);
      EXPECT_EQ(k.tau, 0.0);
    }
  }
}

TEST_F(TwoBlocks, StickStiffnessIsTheDerivativeOfTheForce) {
  const nmm::InterfaceLaw law = contact_law();
  for (int trial = 0; trial < 20; ++trial) {
    const bool wall = trial % 2 == 0;
    const std::vector<WallLine> walls{random_wall()};
    const ContactPoint c = wall ? wall_point(1, random_point(1), walls[0]) : pair_point(0, 3, 0.1);
    const ContactState st = state_of(InterfaceState::Stick, 2e-4);
    const Eigen::VectorXd d = random_d(1e-3);
    const ContactTerms k0 = contact_terms(space, c, law, st, d, walls, 0.4);
    const auto dofs = contact_dofs(space, c);
    const double h = 1e-4;
    for (int col = 0; col < (wall ? 6 : 12); ++col) {
      Eigen::VectorXd dh = d;
      dh[dofs[col]] += h;
      const ContactTerms k1 = contact_terms(space, c, law, st, dh, walls, 0.4);
      const nmm::Vector12d fd = (k1.force - k0.force) / h;
      EXPECT_LE((fd - k0.stiffness.col(col)).norm(), 1e-7 * k0.stiffness.norm()) << "column " << col;
    }
  }
}

/// A on a wall y = 0 at x = (0.5, 0), on the bottom edge of element 0 (nodes (0,0),
/// (1,0), (1,1): weights 1/2, 1/2, 0): n = (0, −1), s = (1, 0).
class OnWall : public TwoBlocks {
 protected:
  std::vector<WallLine> walls{WallLine{{0, 0}, {0, 1}, {0, 0}, 30}};
  nmm::InterfaceLaw law = nmm::crack_law(1e10, 1e9, 10);  // its friction angle is not used
  ContactPoint c = [this] {
    ContactPoint p = wall_point(0, {0.5, 0}, walls[0]);
    p.area = 0.5;
    return p;
  }();
  Eigen::VectorXd moved(const Vec2& v) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(space.n_dofs());
    translate_block(d, 0, v);
    return d;
  }
};

TEST_F(OnWall, StickValuesByHand) {
  // A moved by (1e-3, −2e-3): δn = −2e-3, δs = s·(0 − u) = −1e-3.
  const Eigen::VectorXd d = moved({1e-3, -2e-3});
  const ContactTerms k = contact_terms(space, c, law, state_of(InterfaceState::Stick, 2e-4), d, walls, 0);
  EXPECT_NEAR(k.dn, -2e-3, 1e-18);
  EXPECT_NEAR(k.ds, -1e-3, 1e-18);
  EXPECT_NEAR(k.sigma_n, -2e7, 1e-6);
  EXPECT_NEAR(k.tau, 1e9 * (-1e-3 - 2e-4), 1e-6);
  // The wall pushes A up (+y) and the spring pulls it back along −x.
  const Vec2 f = force_on_model(k, c);
  EXPECT_NEAR(f.x(), 0.5 * 1e9 * (-1.2e-3), 1e-6);
  EXPECT_NEAR(f.y(), 0.5 * 2e7, 1e-6);
  // K on A's cover 0: area w0² (kn n nᵀ + ks s sᵀ) = 0.125 diag(ks, kn); cover 2 has
  // w = 0, the wall's 6 dofs nothing.
  EXPECT_NEAR(k.stiffness(0, 0), 0.125 * 1e9, 1e-6);
  EXPECT_NEAR(k.stiffness(1, 1), 0.125 * 1e10, 1e-5);
  EXPECT_NEAR(k.stiffness(0, 1), 0.0, 1e-6);
  EXPECT_NEAR(k.stiffness(1, 3), 0.125 * 1e10, 1e-5);
  EXPECT_EQ((k.stiffness.block<2, 2>(4, 4).norm()), 0.0);
  // Internal force on cover 0: area w0 Nᵀ... = −w0 area (σn n + τ s).
  EXPECT_NEAR(k.force[0], -0.5 * f.x(), 1e-6);
  EXPECT_NEAR(k.force[1], -0.5 * f.y(), 1e-6);
}

TEST_F(OnWall, SlideUsesTheWallFriction) {
  const Eigen::VectorXd d = moved({5e-2, -2e-3});  // δs = −5e-2, δn = −2e-3
  const ContactTerms k = contact_terms(space, c, law, state_of(InterfaceState::Slide, 1e-3), d, walls, 0);
  EXPECT_NEAR(k.sigma_n, -2e7, 1e-6);
  EXPECT_NEAR(k.tau, -2e7 * kTan30, 1e-6);  // sign(δs − s_p) < 0, |σn| tan 30° (the wall's)
  // Only the normal term stiffens: cover 0's x row (along s) has no stiffness.
  EXPECT_NEAR(k.stiffness(0, 0), 0.0, 1e-9);
  EXPECT_NEAR(k.stiffness(1, 1), 0.125 * 1e10, 1e-5);
  const Vec2 f = force_on_model(k, c);
  EXPECT_NEAR(f.x(), -0.5 * 2e7 * kTan30, 1e-6);
  EXPECT_NEAR(f.y(), 0.5 * 2e7, 1e-6);
}

TEST_F(OnWall, UpdateGivesOpenStickSlide) {
  ContactState committed, trial;  // Open, no slip
  // Penetration with little shear: Stick, the committed slip kept.
  committed.shear_slip = 1e-4;
  EXPECT_EQ(update_contact(space, c, law, committed, moved({1e-3, -2e-3}), walls, 0, trial), 1);
  EXPECT_EQ(trial.mode, InterfaceState::Stick);
  EXPECT_EQ(trial.shear_slip, 1e-4);
  EXPECT_EQ(update_contact(space, c, law, committed, moved({1e-3, -2e-3}), walls, 0, trial), 0);
  // Large shear: Slide with the wall's 30° (the law's 10° would give another slip).
  EXPECT_EQ(update_contact(space, c, law, committed, moved({5e-2, -2e-3}), walls, 0, trial), 1);
  EXPECT_EQ(trial.mode, InterfaceState::Slide);
  const double tau = -2e7 * kTan30;
  EXPECT_NEAR(trial.shear_slip, -5e-2 - tau / 1e9, 1e-15);
  // The slid state carries exactly the Coulomb stress at that d.
  const ContactTerms k = contact_terms(space, c, law, trial, moved({5e-2, -2e-3}), walls, 0);
  EXPECT_NEAR(k.tau, tau, 1e-6);
  EXPECT_NEAR(1e9 * (k.ds - trial.shear_slip), tau, 1e-6);
  // Apart: Open, the spring restarts at δs.
  EXPECT_EQ(update_contact(space, c, law, committed, moved({3e-3, 1e-3}), walls, 0, trial), 1);
  EXPECT_EQ(trial.mode, InterfaceState::Open);
  EXPECT_NEAR(trial.shear_slip, -3e-3, 1e-18);
  // The wall moving up by 2e-3 closes the same configuration again.
  walls[0].velocity = {0, 1e-3};
  EXPECT_EQ(update_contact(space, c, law, committed, moved({0, 0}), walls, 2.0, trial), 1);
  EXPECT_EQ(trial.mode, InterfaceState::Stick);
}

TEST_F(OnWall, RejectsBadInput) {
  const Eigen::VectorXd d = moved({0, 0});
  ContactState st;
  EXPECT_THROW(contact_terms(space, c, nmm::crack_law(0.0), st, d, walls, 0), std::invalid_argument);
  EXPECT_THROW(contact_terms(space, c, nmm::crack_law(1e9, -1.0), st, d, walls, 0), std::invalid_argument);
  EXPECT_THROW(contact_terms(space, c, law, st, d, {}, 0), std::invalid_argument);
  EXPECT_THROW(update_contact(space, c, law, st, d, {}, 0, st), std::invalid_argument);
}

}  // namespace
}  // namespace nmmkit::pnmm
