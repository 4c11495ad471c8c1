#include "nmm/element_integrals.hpp"

namespace nmmkit::nmm {

namespace {

// Weights about the element's local origin o (CoverSpace::origin, triangle node 0):
// w_k(x) = w0_k + g_k · r with r = x - o, w0 = (1, 0, 0) and g_k = ∇w_k.

/// ∫ w_k dA over the element (m²): w0_k A + g_k · ∫r.
Eigen::Vector3d weight_integrals(const CoverSpace& space, Id e) {
  const geometry::Moments& m = space.local_moments(e);
  return Eigen::Vector3d::UnitX() * m.area + space.weight_gradients(e) * Vec2(m.x, m.y);
}

}  // namespace

Matrix6d stiffness(const CoverSpace& space, Id e, const Eigen::Matrix3d& D, double thickness) {
  const Matrix36d& B = space.B(e);
  const Matrix6d K = B.transpose() * (D * B) * (space.area(e) * thickness);
  return (K + K.transpose()) / 2;  // exactly symmetric despite rounding
}

Vector6d body_force(const CoverSpace& space, Id e, const Vec2& b, double thickness) {
  const Eigen::Vector3d W = weight_integrals(space, e);
  Vector6d f;
  for (int k = 0; k < 3; ++k) f.segment<2>(2 * k) = thickness * W[k] * b;
  return f;
}

Vector6d initial_stress_force(const CoverSpace& space, Id e, const Eigen::Vector3d& sigma0,
                              double thickness) {
  return -thickness * space.area(e) * (space.B(e).transpose() * sigma0);
}

Matrix6d consistent_mass(const CoverSpace& space, Id e, double rho, double thickness) {
  // ∫ w_j w_k = ∫ (w0_j + g_j·r)(w0_k + g_k·r)
  //           = w0_j w0_k A + w0_j (g_k·∫r) + w0_k (g_j·∫r) + g_jᵀ (∫r rᵀ) g_k.
  const geometry::Moments& m = space.local_moments(e);
  const Matrix32d& g = space.weight_gradients(e);
  const Eigen::Vector3d w0 = Eigen::Vector3d::UnitX();
  Eigen::Matrix2d m2;
  m2 << m.xx, m.xy, m.xy, m.yy;
  const Eigen::Vector3d gm1 = g * Vec2(m.x, m.y);
  const Eigen::Matrix3d W = m.area * w0 * w0.transpose() + w0 * gm1.transpose() +
                            gm1 * w0.transpose() + g * m2 * g.transpose();
  Matrix6d M = Matrix6d::Zero();
  const double s = rho * thickness;
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) {
      const double v = s * (W(j, k) + W(k, j)) / 2;  // symmetric to the last bit
      M(2 * j, 2 * k) = v;
      M(2 * j + 1, 2 * k + 1) = v;
    }
  return M;
}

Vector6d lumped_mass(const CoverSpace& space, Id e, double rho, double thickness) {
  const Eigen::Vector3d W = weight_integrals(space, e);
  Vector6d m;
  for (int k = 0; k < 3; ++k) m.segment<2>(2 * k).setConstant(rho * thickness * W[k]);
  return m;
}

}  // namespace nmmkit::nmm
