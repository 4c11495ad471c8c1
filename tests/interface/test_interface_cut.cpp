// pair_joint_faces on a real geometry::cut: a polyline joint across a 4 × 2 plate and a
// partial joint that ends inside it at both tips.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/cut.hpp"
#include "geometry/domain.hpp"
#include "geometry/mesh.hpp"
#include "geometry/polygon.hpp"
#include "nmm/interface.hpp"

using namespace nmmkit;
using namespace nmmkit::nmm;

namespace {

struct Plate {
  geometry::DomainSpec domain;
  geometry::CutResult cut;
  Id full = -1, partial = -1;  // curve ids
};

Plate make_plate(double h) {
  Plate p;
  geometry::DomainSpec& d = p.domain;
  d.outer = {{0, 0}, {4, 0}, {4, 2}, {0, 2}};
  d.joints.push_back({{{0, 0.9}, {2.03, 1.21}, {4, 0.95}}, "full", "", 1});
  d.joints.push_back({{{2.6, 0.4}, {3.4, 0.55}}, "partial", "", 2});
  d = geometry::validate_domain(d);
  p.cut = geometry::cut(d, geometry::mesh_polygon(d.outer, [h](const Vec2&) { return h; }));
  for (Id c = 0; c < static_cast<Id>(p.cut.curves.size()); ++c) {
    if (p.cut.curves[c].name == "full") p.full = c;
    if (p.cut.curves[c].name == "partial") p.partial = c;
  }
  return p;
}

double polyline_length(const std::vector<Vec2>& line) {
  double sum = 0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) sum += (line[i + 1] - line[i]).norm();
  return sum;
}

bool element_contains(const geometry::CutResult& cut, Id e, const Vec2& x) {
  for (Id a : cut.elements[e].atoms)
    if (geometry::contains(cut.atoms[a].ring, x)) return true;
  return false;
}

}  // namespace

class InterfaceOnCutSizes : public ::testing::TestWithParam<double> {};

TEST_P(InterfaceOnCutSizes, FullJointIsPairedOverItsLengthWithAAndBOnOppositeSides) {
  const Plate plate = make_plate(GetParam());
  const auto& cut = plate.cut;
  ASSERT_GE(plate.full, 0);
  const auto pieces = pair_joint_faces(cut);
  double full = 0, partial = 0;
  std::vector<double> covered(cut.elements.size(), 0.0);
  for (const auto& p : pieces) {
    const double L = (p.q - p.p).norm();
    ASSERT_GT(L, 0);
    EXPECT_LT(p.element_a, p.element_b);
    (p.curve == plate.full ? full : partial) += L;
    if (p.curve == plate.full) {
      covered[p.element_a] += L;
      covered[p.element_b] += L;
    }
    // A just behind the piece, B just in front (n from A into B).
    const InterfaceFrame f = interface_frame(p);
    const Vec2 mid = 0.5 * (p.p + p.q);
    EXPECT_TRUE(element_contains(cut, p.element_a, mid - 1e-7 * f.n));
    EXPECT_TRUE(element_contains(cut, p.element_b, mid + 1e-7 * f.n));
  }
  EXPECT_NEAR(full, polyline_length(plate.domain.joints[0].polyline), 1e-9);
  // Every face of the full joint is paired over its whole length, on both sides.
  for (Id e = 0; e < static_cast<Id>(cut.elements.size()); ++e) {
    double faces = 0;
    for (const auto& s : cut.elements[e].joint_faces)
      if (s.curve == plate.full) faces += (s.b - s.a).norm();
    EXPECT_NEAR(covered[e], faces, 1e-9) << "element " << e;
  }
  // The partial joint pairs only where it separates elements: each of its faces is
  // either paired or an antenna (its reverse face is in the same element: a tip inside a
  // triangle whose covers it does not split).
  const double partial_length = polyline_length(plate.domain.joints[1].polyline);
  double antenna = 0;
  for (const auto& e : cut.elements)
    for (const auto& s : e.joint_faces) {
      if (s.curve != plate.partial) continue;
      for (const auto& r : e.joint_faces)
        if (r.curve == plate.partial && r.a == s.b && r.b == s.a) antenna += (s.b - s.a).norm();
    }
  EXPECT_GT(partial, 0);
  EXPECT_GT(antenna, 0);  // both tips lie inside triangles
  EXPECT_NEAR(2 * partial + antenna, 2 * partial_length, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(CoverSizes, InterfaceOnCutSizes, ::testing::Values(0.25, 0.4, 0.55));

TEST(InterfaceOnCut, RigidMotionGivesNoJumpAndBlockMotionGivesItsJump) {
  const Plate plate = make_plate(0.25);
  const auto& cut = plate.cut;
  ASSERT_EQ(cut.n_blocks, 2);  // the full joint splits the plate; the partial one does not
  const CoverSpace space(cut);
  const auto pieces = pair_joint_faces(cut);
  ASSERT_FALSE(pieces.empty());
  std::vector<Id> cover_block(cut.covers.size(), -1);
  for (Id e = 0; e < static_cast<Id>(cut.elements.size()); ++e)
    for (Id c : cut.elements[e].covers) cover_block[c] = cut.element_block[e];

  const Vec2 v(2e-3, -1e-3);
  Eigen::VectorXd rigid(space.n_dofs()), block(space.n_dofs());
  for (Id c = 0; c < space.n_covers(); ++c) {
    rigid.segment<2>(2 * c) = v;
    block.segment<2>(2 * c) = cover_block[c] == 1 ? v : Vec2::Zero();
  }
  for (const auto& p : pieces) {
    const Vector12d dr = gather(space, p, rigid), db = gather(space, p, block);
    const double sign = cut.element_block[p.element_b] - cut.element_block[p.element_a];
    for (const Vec2& x : interface_gauss_points(p)) {
      const Matrix2x12d N = jump_matrix(space, p, x);
      EXPECT_NEAR((N * dr).norm(), 0, 1e-15);
      // δ = u_B - u_A: ±v across the full joint, 0 across the partial one.
      EXPECT_NEAR((N * db - sign * v).norm(), 0, 1e-15);
      if (p.curve == plate.partial) {
        EXPECT_EQ(sign, 0);
      }
    }
  }
  // The partial joint's pieces all carry a jump for some d (none is identically zero):
  // a random d gives a nonzero N d_e.
  const Eigen::VectorXd d = Eigen::VectorXd::Random(space.n_dofs());
  for (const auto& p : pieces)
    if (p.curve == plate.partial) {
      const Vec2 mid = 0.5 * (p.p + p.q);
      EXPECT_GT((jump_matrix(space, p, mid) * gather(space, p, d)).norm(), 1e-6);
    }
}
