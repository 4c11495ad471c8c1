#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "nmm/cover_space.hpp"

using namespace nmmkit;
using namespace nmmkit::nmm;

namespace {

// A linear displacement field u(x) = u0 + G x (m); its strain is (G00, G11, G01 + G10).
const Vec2 kU0(1e-3, -2e-3);
Eigen::Matrix2d gradient() {
  Eigen::Matrix2d G;
  G << 1e-3, 3e-4, -5e-4, 2e-3;
  return G;
}
Vec2 linear_field(const Vec2& x) { return kU0 + gradient() * x; }

/// Cover displacements of the linear field: order-0 covers with P1 weights reproduce
/// any linear field when d_c = u(node of c).
Eigen::VectorXd interpolate(const geometry::CutResult& cut, const CoverSpace& space) {
  Eigen::VectorXd d(space.n_dofs());
  for (Id c = 0; c < space.n_covers(); ++c)
    d.segment<2>(2 * c) = linear_field(cut.mesh.nodes[cut.covers[c].node]);
  return d;
}

void expect_reproduces_linear_field(const geometry::CutResult& cut) {
  const CoverSpace space(cut);
  const Eigen::VectorXd d = interpolate(cut, space);
  const Eigen::Matrix2d G = gradient();
  const Eigen::Vector3d exact(G(0, 0), G(1, 1), G(0, 1) + G(1, 0));
  for (Id e = 0; e < space.n_elements(); ++e) {
    const Eigen::Vector3d eps = space.strain(e, d);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(eps[i], exact[i], 1e-14) << "element " << e;
    // Displacement at the atoms' vertices and centroid.
    for (Id a : cut.elements[e].atoms)
      for (const Vec2& x : cut.atoms[a].ring) {
        const Vec2 u = space.displacement(e, x, d), ue = linear_field(x);
        EXPECT_NEAR(u.x(), ue.x(), 1e-15);
        EXPECT_NEAR(u.y(), ue.y(), 1e-15);
      }
  }
}

}  // namespace

TEST(CoverSpace, TwoTriangleSquareReproducesLinearField) {
  expect_reproduces_linear_field(test::two_triangle_square());
}

TEST(CoverSpace, TwoAtomElementReproducesLinearField) {
  expect_reproduces_linear_field(test::split_triangle());
}

TEST(CoverSpace, CountsDofsAndSize) {
  const auto cut = test::two_triangle_square();
  const CoverSpace space(cut);
  EXPECT_EQ(space.n_covers(), 4);
  EXPECT_EQ(space.n_dofs(), 8);
  EXPECT_EQ(space.n_elements(), 2);
  EXPECT_EQ(space.covers(1), (std::array<Id, 3>{0, 3, 2}));
  EXPECT_EQ(space.dofs(1), (std::array<Id, 6>{0, 1, 6, 7, 4, 5}));
  EXPECT_DOUBLE_EQ(space.size(0), 1.0);  // sqrt(2 · 1/2)
  EXPECT_DOUBLE_EQ(space.area(0), 0.5);
}

TEST(CoverSpace, WeightsArePartitionOfUnityAndNodal) {
  const auto cut = test::split_triangle();
  const CoverSpace space(cut);
  for (int k = 0; k < 3; ++k) {
    const auto w = space.weights(0, cut.mesh.nodes[k]);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(w[j], j == k ? 1.0 : 0.0, 1e-15);
  }
  for (const Vec2& x : {Vec2(0.3, 0.2), Vec2(5, -3), Vec2(-1, 7)}) {
    const auto w = space.weights(0, x);
    EXPECT_NEAR(w[0] + w[1] + w[2], 1.0, 1e-14);
  }
  EXPECT_NEAR(space.weight_gradients(0).colwise().sum().norm(), 0, 1e-15);
}

TEST(CoverSpace, MomentsSumOverAtoms) {
  // Triangle (0,0), (2,0), (0.5,1.5): area 1.5, centroid (5/6, 1/2).
  const auto cut = test::split_triangle();
  const CoverSpace space(cut);
  const geometry::Moments& m = space.moments(0);
  const geometry::Moments whole = geometry::moments(cut.mesh.nodes);
  EXPECT_NEAR(m.area, 1.5, 1e-15);
  EXPECT_NEAR(m.x, 1.5 * 5.0 / 6, 1e-14);
  EXPECT_NEAR(m.y, 1.5 * 0.5, 1e-14);
  EXPECT_NEAR(m.xx, whole.xx, 1e-14);
  EXPECT_NEAR(m.xy, whole.xy, 1e-14);
  EXPECT_NEAR(m.yy, whole.yy, 1e-14);
  // About node 0 = (0, 0) they are the same.
  EXPECT_EQ(space.origin(0), Vec2(0, 0));
  EXPECT_NEAR(space.local_moments(0).x, m.x, 1e-15);
  EXPECT_NEAR(space.local_moments(0).yy, m.yy, 1e-15);
  EXPECT_NEAR(space.size(0), std::sqrt(3.0), 1e-15);
}

TEST(CoverSpace, RejectsBadInput) {
  auto cut = test::two_triangle_square();
  cut.elements[0].covers[1] = 9;
  EXPECT_THROW(CoverSpace{cut}, std::invalid_argument);
  cut = test::two_triangle_square();
  std::swap(cut.mesh.triangles[0][1], cut.mesh.triangles[0][2]);  // clockwise
  EXPECT_THROW(CoverSpace{cut}, std::invalid_argument);
  cut = test::two_triangle_square();
  cut.atoms[0].triangle = 1;
  EXPECT_THROW(CoverSpace{cut}, std::invalid_argument);
}
