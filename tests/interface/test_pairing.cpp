// pair_joint_faces on hand-built CutResults (tests/interface/strips.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "nmm/interface.hpp"
#include "strips.hpp"

using namespace nmmkit;
using namespace nmmkit::nmm;

namespace {

double total_length(const std::vector<InterfacePiece>& pieces) {
  double sum = 0;
  for (const auto& p : pieces) sum += (p.q - p.p).norm();
  return sum;
}

double face_length(const geometry::ManifoldElement& e) {
  double sum = 0;
  for (const auto& f : e.joint_faces) sum += (f.b - f.a).norm();
  return sum;
}

/// True when x lies inside one of the element's atoms.
bool element_contains(const geometry::CutResult& cut, Id e, const Vec2& x) {
  for (Id a : cut.elements[e].atoms)
    if (geometry::contains(cut.atoms[a].ring, x)) return true;
  return false;
}

/// A lies just behind the piece (−n side), B just in front (+n side).
void expect_sides(const geometry::CutResult& cut, const InterfacePiece& p) {
  const InterfaceFrame f = interface_frame(p);
  const Vec2 mid = 0.5 * (p.p + p.q);
  const double eps = 1e-6;
  EXPECT_TRUE(element_contains(cut, p.element_a, mid - eps * f.n)) << "A behind the piece";
  EXPECT_TRUE(element_contains(cut, p.element_b, mid + eps * f.n)) << "B in front of the piece";
  EXPECT_FALSE(element_contains(cut, p.element_a, mid + eps * f.n));
  EXPECT_FALSE(element_contains(cut, p.element_b, mid - eps * f.n));
}

/// p → q runs along one of A's faces (same direction, on it).
void expect_along_a(const geometry::CutResult& cut, const InterfacePiece& p) {
  bool found = false;
  for (const auto& f : cut.elements[p.element_a].joint_faces) {
    const Vec2 d = f.b - f.a;
    const double L = d.norm();
    const double off_p = std::abs(d.x() * (p.p - f.a).y() - d.y() * (p.p - f.a).x()) / L;
    const double off_q = std::abs(d.x() * (p.q - f.a).y() - d.y() * (p.q - f.a).x()) / L;
    const double tp = (p.p - f.a).dot(d) / (L * L), tq = (p.q - f.a).dot(d) / (L * L);
    if (off_p < 1e-12 && off_q < 1e-12 && tp >= -1e-12 && tq <= 1 + 1e-12 && tq > tp) found = true;
  }
  EXPECT_TRUE(found) << "piece (" << p.p.transpose() << ") → (" << p.q.transpose()
                     << ") does not run along a face of element " << p.element_a;
}

}  // namespace

TEST(Pairing, FullJointPairsBothSidesOverItsWholeLength) {
  const auto cut = test::full_strip();
  const auto pieces = pair_joint_faces(cut);
  ASSERT_EQ(pieces.size(), 4u);
  EXPECT_NEAR(total_length(pieces), 2.0, 1e-14);
  // Every element's joint faces are covered exactly once, as A or as B.
  std::vector<double> covered(cut.elements.size(), 0.0);
  for (const auto& p : pieces) {
    EXPECT_LT(p.element_a, p.element_b);
    EXPECT_EQ(cut.elements[p.element_a].triangle, cut.elements[p.element_b].triangle);
    EXPECT_EQ(p.curve, 0);
    EXPECT_EQ(p.p.y(), test::kJointY);
    EXPECT_EQ(p.q.y(), test::kJointY);
    covered[p.element_a] += (p.q - p.p).norm();
    covered[p.element_b] += (p.q - p.p).norm();
    expect_sides(cut, p);
    expect_along_a(cut, p);
  }
  for (std::size_t e = 0; e < cut.elements.size(); ++e)
    EXPECT_NEAR(covered[e], face_length(cut.elements[e]), 1e-14) << "element " << e;
  // Both orientations occur (A below in even triangles, above in odd ones).
  int a_below = 0;
  for (const auto& p : pieces) a_below += interface_frame(p).n.y() > 0;
  EXPECT_EQ(a_below, 2);
}

TEST(Pairing, JointEndingInsidePairsOnlyWhereCoversDiffer) {
  const auto cut = test::partial_strip();
  const auto pieces = pair_joint_faces(cut);
  // T0 (x in [0.5, 1]) and T1 (x in [0, 0.5]) pair; T3's antenna is one element on both
  // sides and is left out, so 1 of the joint's 1.25 m carries springs.
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_NEAR(total_length(pieces), 1.0, 1e-14);
  for (const auto& p : pieces) {
    EXPECT_NE(cut.elements[p.element_a].triangle, 3);
    expect_sides(cut, p);
    expect_along_a(cut, p);
  }
  // The jump where only node 0's cover differs tapers to zero at edge 1-4 (x = 1),
  // beyond which the covers are shared.
  const CoverSpace space(cut);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(space.n_dofs());
  d.segment<2>(2 * 6) = Vec2(0, 1e-3);  // cover 6: node 0 above the joint
  for (const auto& p : pieces) {
    if (cut.elements[p.element_a].triangle != 0) continue;
    const Vec2 at_edge = p.p.x() == 1 ? p.p : p.q;
    const Vec2 inner = p.p.x() == 1 ? p.q : p.p;
    EXPECT_NEAR(interface_jump(space, p, at_edge, d).normal, 0.0, 1e-18);
    EXPECT_NEAR(std::abs(interface_jump(space, p, inner, d).normal), 0.5e-3, 1e-15);
  }
}

namespace {

/// grid(1, 1): T0 (0,0)-(1,0)-(1,1) and T1 (0,0)-(1,1)-(0,1), a joint along the
/// diagonal 0 → 3 from (0,0) to `end`. T1's covers for nodes 0 and 3 are given.
geometry::CutResult diagonal(const Vec2& end, Id t1_cover0, Id t1_cover3,
                             std::vector<Vec2> t0_splits = {}) {
  geometry::CutResult cut = test::grid(1, 1);
  cut.curves = {{geometry::CurveKind::Joint, "diag", 0}};
  while (static_cast<Id>(cut.covers.size()) <= std::max(t1_cover0, t1_cover3))
    cut.covers.push_back({0});
  cut.elements[1].covers = {t1_cover0, t1_cover3, 2};
  // T0 lies right of the diagonal: its face runs end → (0,0), maybe in pieces.
  std::vector<Vec2> pts{end};
  pts.insert(pts.end(), t0_splits.begin(), t0_splits.end());
  pts.push_back({0, 0});
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) cut.elements[0].joint_faces.push_back({pts[i], pts[i + 1], 0});
  cut.elements[1].joint_faces.push_back({{0, 0}, end, 0});
  return cut;
}

}  // namespace

TEST(Pairing, PieceWhoseJumpIsIdenticallyZeroIsDropped) {
  // A joint along a mesh edge that ends inside the patches of both edge nodes: the same
  // covers on both sides, so u_A = u_B on the edge for every d.
  EXPECT_TRUE(pair_joint_faces(diagonal({0.5, 0.5}, 0, 3)).empty());
  // With another cover for node 0 on one side the jump is w_0 (d_4 - d_0): kept.
  const auto cut = diagonal({0.5, 0.5}, 4, 3);
  const auto pieces = pair_joint_faces(cut);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].element_a, 0);
  EXPECT_EQ(pieces[0].element_b, 1);
  EXPECT_EQ(pieces[0].p, Vec2(0.5, 0.5));
  EXPECT_EQ(pieces[0].q, Vec2(0, 0));
  // n from A (right of the diagonal) into B.
  const InterfaceFrame f = interface_frame(pieces[0]);
  EXPECT_NEAR(f.n.x(), -std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(f.n.y(), std::sqrt(0.5), 1e-15);
}

TEST(Pairing, PartialOverlapsSplitIntoPiecesInAnyInputOrder) {
  // A's face in three pieces, B's in one: three pieces, ends exactly at A's split points.
  auto cut = diagonal({1, 1}, 4, 5, {{0.7, 0.7}, {0.2, 0.2}});
  for (int trial = 0; trial < 5; ++trial) {
    const auto pieces = pair_joint_faces(cut);
    ASSERT_EQ(pieces.size(), 3u);
    EXPECT_NEAR(total_length(pieces), std::sqrt(2.0), 1e-14);
    std::vector<double> starts;
    for (const auto& p : pieces) {
      EXPECT_EQ(p.element_a, 0);
      expect_along_a(cut, p);
      starts.push_back(p.p.x());
    }
    std::sort(starts.begin(), starts.end());
    EXPECT_EQ(starts, (std::vector<double>{0.2, 0.7, 1.0}));
    std::mt19937 rng(trial);
    std::shuffle(cut.elements[0].joint_faces.begin(), cut.elements[0].joint_faces.end(), rng);
  }
  // B split differently from A: the overlaps of the two splittings.
  cut = diagonal({1, 1}, 4, 5, {{0.5, 0.5}});
  cut.elements[1].joint_faces = {{{0, 0}, {0.25, 0.25}, 0}, {{0.25, 0.25}, {1, 1}, 0}};
  const auto pieces = pair_joint_faces(cut);
  ASSERT_EQ(pieces.size(), 3u);
  EXPECT_NEAR(total_length(pieces), std::sqrt(2.0), 1e-14);
}

TEST(Pairing, NearlyVerticalFacesOnBothSidesOfTheAngleCutPair) {
  // Directions just either side of ±90°: canonical angles near +π/2 and -π/2 must meet.
  geometry::CutResult cut = test::grid(1, 1);
  cut.curves = {{geometry::CurveKind::Joint, "v", 0}};
  for (Id c = 4; c < 7; ++c) cut.covers.push_back({c - 4});
  cut.elements[1].covers = {4, 5, 6};
  const double e = 1e-13;
  cut.elements[0].joint_faces = {{{0.5, 0}, {0.5 + e, 1}, 0}};   // direction (e, 1)
  cut.elements[1].joint_faces = {{{0.5 + e, 1}, {0.5 + 2 * e, 0}, 0}};  // (e, -1)
  const auto pieces = pair_joint_faces(cut);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_NEAR(total_length(pieces), 1.0, 1e-12);
}

TEST(Pairing, UnmatchedFacesAreNotPaired) {
  // One side only (a joint along the boundary), same direction on both, other curve,
  // parallel but offset, or touching end to end: no pieces.
  geometry::CutResult cut = test::grid(1, 1);
  cut.curves = {{geometry::CurveKind::Joint, "a", 0}, {geometry::CurveKind::Joint, "b", 1}};
  for (Id c = 4; c < 7; ++c) cut.covers.push_back({c - 4});
  cut.elements[1].covers = {4, 5, 6};
  cut.elements[0].joint_faces = {{{0.1, 0.5}, {0.9, 0.5}, 0}};
  EXPECT_TRUE(pair_joint_faces(cut).empty());
  cut.elements[1].joint_faces = {{{0.1, 0.5}, {0.9, 0.5}, 0}};  // same direction
  EXPECT_TRUE(pair_joint_faces(cut).empty());
  cut.elements[1].joint_faces = {{{0.9, 0.5}, {0.1, 0.5}, 1}};  // other curve
  EXPECT_TRUE(pair_joint_faces(cut).empty());
  cut.elements[1].joint_faces = {{{0.9, 0.5 + 1e-6}, {0.1, 0.5 + 1e-6}, 0}};  // offset
  EXPECT_TRUE(pair_joint_faces(cut).empty());
  cut.elements[1].joint_faces = {{{1.5, 0.5}, {0.9, 0.5}, 0}};  // end to end
  EXPECT_TRUE(pair_joint_faces(cut).empty());
  cut.elements[1].joint_faces = {{{0.95, 0.5}, {0.05, 0.5}, 0}};  // now it overlaps
  const auto pieces = pair_joint_faces(cut);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].p, Vec2(0.1, 0.5));
  EXPECT_EQ(pieces[0].q, Vec2(0.9, 0.5));
}
