#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "fixtures.hpp"
#include "nmm/element_integrals.hpp"
#include "nmm/elasticity.hpp"

using namespace nmmkit;
using namespace nmmkit::nmm;

namespace {

const double kE = 20e9, kNu = 0.3, kT = 0.5;

/// The element's rigid modes in local dofs: x and y translation, rotation about the
/// origin (u = θ × x with θ = 1: u = (-y, x) at each cover's node).
Eigen::Matrix<double, 6, 3> rigid_modes(const geometry::CutResult& cut, const CoverSpace& s, Id e) {
  Eigen::Matrix<double, 6, 3> R = Eigen::Matrix<double, 6, 3>::Zero();
  for (int k = 0; k < 3; ++k) {
    const Vec2& x = cut.mesh.nodes[cut.covers[s.covers(e)[k]].node];
    R(2 * k, 0) = 1;
    R(2 * k + 1, 1) = 1;
    R(2 * k, 2) = -x.y();
    R(2 * k + 1, 2) = x.x();
  }
  return R;
}

/// ∫ f g over a triangle for f, g linear with corner values f_v, g_v:
/// A/12 (Σ f_v g_v + Σ f_v Σ g_v).
double triangle_product_integral(double area, const Eigen::Vector3d& f, const Eigen::Vector3d& g) {
  return area / 12 * (f.dot(g) + f.sum() * g.sum());
}

void expect_stiffness_properties(const geometry::CutResult& cut) {
  const CoverSpace space(cut);
  for (const Plane plane : {Plane::Strain, Plane::Stress}) {
    const Eigen::Matrix3d D = elasticity_matrix(kE, kNu, plane);
    for (Id e = 0; e < space.n_elements(); ++e) {
      const Matrix6d K = stiffness(space, e, D, kT);
      EXPECT_EQ((K - K.transpose()).norm(), 0.0);
      const Eigen::Matrix<double, 6, 3> R = rigid_modes(cut, space, e);
      EXPECT_LT((K * R).norm(), 1e-10 * K.norm() * R.norm());
      // Rank 3: the three strain modes carry energy.
      Eigen::SelfAdjointEigenSolver<Matrix6d> eig(K);
      EXPECT_GT(eig.eigenvalues()[3], 1e-3 * eig.eigenvalues()[5]);
      // Energy of a constant strain: dᵀ K d = t A εᵀ D ε (the field relative to node 0,
      // so that far from the origin d stays the size of the strain times the element).
      Vector6d d;
      Eigen::Matrix2d G;
      G << 1e-3, 2e-4, -3e-4, -5e-4;
      for (int k = 0; k < 3; ++k)
        d.segment<2>(2 * k) =
            G * (cut.mesh.nodes[cut.covers[space.covers(e)[k]].node] - cut.mesh.nodes[0]);
      const Eigen::Vector3d eps(G(0, 0), G(1, 1), G(0, 1) + G(1, 0));
      const double energy = kT * space.area(e) * eps.dot(D * eps);
      EXPECT_NEAR(d.dot(K * d), energy, 1e-12 * energy);
    }
  }
}

}  // namespace

TEST(ElementIntegrals, StiffnessSymmetricWithRigidNullSpace) {
  expect_stiffness_properties(test::two_triangle_square());
  expect_stiffness_properties(test::split_triangle());
  expect_stiffness_properties(test::grid(2, 3, 4e-2, 1e-2, 1e3, -2e3));
}

TEST(ElementIntegrals, BodyForceSumsToWeight) {
  for (const auto& cut : {test::two_triangle_square(), test::split_triangle()}) {
    const CoverSpace space(cut);
    const Vec2 b(1e3, -2.7e4);  // N/m³
    for (Id e = 0; e < space.n_elements(); ++e) {
      const Vector6d f = body_force(space, e, b, kT);
      const double A = space.area(e);
      EXPECT_NEAR(f[0] + f[2] + f[4], b.x() * A * kT, 1e-12 * b.norm() * A);
      EXPECT_NEAR(f[1] + f[3] + f[5], b.y() * A * kT, 1e-12 * b.norm() * A);
      // A whole triangle gives a third to each cover.
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(f[2 * k + 1], b.y() * A * kT / 3, 1e-12 * b.norm() * A);
    }
  }
}

TEST(ElementIntegrals, PartialElementIntegratesOverItsAtomsOnly) {
  // Keep only atom 0 of the split triangle: the sub-triangle (0,0), (1,0), (0.5,1.5).
  auto cut = test::split_triangle();
  cut.elements[0].atoms = {0};
  const CoverSpace space(cut);
  const auto& ring = cut.atoms[0].ring;
  Eigen::Matrix3d Wv;  // Wv(v, k) = w_k at vertex v of the atom
  for (int v = 0; v < 3; ++v) {
    const auto w = space.weights(0, ring[v]);
    Wv.row(v) << w[0], w[1], w[2];
  }
  const double A = 0.75, rho = 2600;
  EXPECT_NEAR(space.area(0), A, 1e-15);

  const Vector6d f = body_force(space, 0, Vec2(0, -1), 1.0);
  const Matrix6d M = consistent_mass(space, 0, rho, kT);
  const Vector6d m = lumped_mass(space, 0, rho, kT);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(f[2 * k + 1], -A * Wv.col(k).mean(), 1e-15);  // ∫w_k = A · mean of w_k
    for (int j = 0; j < 3; ++j) {
      const double exact = rho * kT * triangle_product_integral(A, Wv.col(j), Wv.col(k));
      EXPECT_NEAR(M(2 * j, 2 * k), exact, 1e-12 * rho * A);
      EXPECT_NEAR(M(2 * j + 1, 2 * k + 1), exact, 1e-12 * rho * A);
      EXPECT_EQ(M(2 * j, 2 * k + 1), 0.0);
    }
    EXPECT_NEAR(m[2 * k], rho * kT * A * Wv.col(k).mean(), 1e-12 * rho * A);
  }
}

TEST(ElementIntegrals, ConsistentMassSumsAndLumpedRowSums) {
  // Far from the origin as well: moments about the centroid keep the entries exact.
  for (const auto& cut : {test::two_triangle_square(), test::split_triangle(),
                          test::grid(2, 2, 2, 2, 1e5, 3e5)}) {
    const CoverSpace space(cut);
    const double rho = 2700;
    for (Id e = 0; e < space.n_elements(); ++e) {
      const Matrix6d M = consistent_mass(space, e, rho, kT);
      const Vector6d lumped = lumped_mass(space, e, rho, kT);
      const double mass = rho * space.area(e) * kT, tol = 1e-12 * mass;
      EXPECT_EQ((M - M.transpose()).norm(), 0.0);
      double mx = 0, my = 0;
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) {
          mx += M(2 * j, 2 * k);
          my += M(2 * j + 1, 2 * k + 1);
          // Whole triangles: ∫ w_j w_k = A/12 (1 + δ_jk).
          EXPECT_NEAR(M(2 * j, 2 * k), mass / 12 * (j == k ? 2 : 1), tol);
        }
      EXPECT_NEAR(mx, mass, tol);
      EXPECT_NEAR(my, mass, tol);
      for (int i = 0; i < 6; ++i) EXPECT_NEAR(lumped[i], M.row(i).sum(), tol);
    }
  }
}

TEST(ElementIntegrals, InitialStressForceByHand) {
  // Element 0 of the square: (0,0), (1,0), (1,1); w0 = 1 - x, w1 = x - y, w2 = y.
  const auto cut = test::two_triangle_square();
  const CoverSpace space(cut);
  const Eigen::Vector3d s0(-10e6, -20e6, 3e6);  // σxx, σyy, σxy (Pa)
  const Vector6d f = initial_stress_force(space, 0, s0, kT);
  const Vec2 grad[3] = {{-1, 0}, {1, -1}, {0, 1}};
  const double A = 0.5;
  for (int k = 0; k < 3; ++k) {
    // f_k = -t A (σxx ∂x w + σxy ∂y w, σxy ∂x w + σyy ∂y w).
    const double fx = -kT * A * (s0[0] * grad[k].x() + s0[2] * grad[k].y());
    const double fy = -kT * A * (s0[2] * grad[k].x() + s0[1] * grad[k].y());
    EXPECT_NEAR(f[2 * k], fx, 1e-9);
    EXPECT_NEAR(f[2 * k + 1], fy, 1e-9);
  }
  EXPECT_NEAR(f[0] + f[2] + f[4], 0, 1e-9);  // self-equilibrated
}
