#include <gtest/gtest.h>

#include "nmm/elasticity.hpp"

using namespace nmmkit::nmm;

TEST(Elasticity, PlaneStrainClosedForm) {
  const double E = 30e9, nu = 0.25;
  const Eigen::Matrix3d D = elasticity_matrix(E, nu, Plane::Strain);
  // λ + 2G, λ, G with λ = Eν/((1+ν)(1-2ν)), G = E/(2(1+ν)).
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), G = E / (2 * (1 + nu));
  const double tol = 1e-15 * E;
  EXPECT_NEAR(D(0, 0), lambda + 2 * G, tol);
  EXPECT_NEAR(D(1, 1), lambda + 2 * G, tol);
  EXPECT_NEAR(D(0, 1), lambda, tol);
  EXPECT_NEAR(D(1, 0), lambda, tol);
  EXPECT_NEAR(D(2, 2), G, tol);
  EXPECT_EQ(D(0, 2), 0);
  EXPECT_EQ(D(1, 2), 0);
  EXPECT_EQ(D(2, 0), 0);
  EXPECT_EQ(D(2, 1), 0);
  EXPECT_DOUBLE_EQ(D(0, 0), 36e9);  // 30e9 · 0.75 / (1.25 · 0.5)
}

TEST(Elasticity, PlaneStressClosedForm) {
  const double E = 200e9, nu = 0.3;
  const Eigen::Matrix3d D = elasticity_matrix(E, nu, Plane::Stress);
  const double c = E / (1 - nu * nu), tol = 1e-15 * E;
  EXPECT_NEAR(D(0, 0), c, tol);
  EXPECT_NEAR(D(1, 1), c, tol);
  EXPECT_NEAR(D(0, 1), c * nu, tol);
  EXPECT_NEAR(D(2, 2), E / (2 * (1 + nu)), tol);
  // Uniaxial stress: σ = (σ, 0, 0) needs ε = (σ/E, -νσ/E, 0).
  const Eigen::Vector3d eps(1e-3, -nu * 1e-3, 0);
  const Eigen::Vector3d s = D * eps;
  EXPECT_NEAR(s[0], E * 1e-3, 1e-12 * E);
  EXPECT_NEAR(s[1], 0, 1e-12 * E);
}

TEST(Elasticity, OutOfPlaneStress) {
  EXPECT_DOUBLE_EQ(out_of_plane_stress(-10e6, -20e6, 0.25, Plane::Strain), -7.5e6);
  EXPECT_EQ(out_of_plane_stress(-10e6, -20e6, 0.25, Plane::Stress), 0);
}
