#include "nmm/boundary_integrals.hpp"

#include <cmath>

namespace nmmkit::nmm {

namespace {

/// 3-point Gauss-Legendre on ξ ∈ [0, 1] (x = a + ξ (b - a)): ξ = 1/2 ∓ √15/10, 1/2 with
/// weights 5/18, 8/18, 5/18; exact to degree 5.
constexpr double kHalfGap = 0.3872983346207417;  // √15 / 10
constexpr double kGaussXi[3] = {0.5 - kHalfGap, 0.5, 0.5 + kHalfGap};
constexpr double kGaussW[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};

Eigen::Vector3d weights3(const CoverSpace& space, Id e, const Vec2& x) {
  const auto w = space.weights(e, x);
  return {w[0], w[1], w[2]};
}

/// ∫_a^b w_j w_k ds (m), exact for weights linear along the segment.
Eigen::Matrix3d weight_products(const CoverSpace& space, Id e, const Vec2& a, const Vec2& b) {
  const Eigen::Vector3d wa = weights3(space, e, a), wb = weights3(space, e, b);
  const double L = (b - a).norm();
  const Eigen::Matrix3d W = L / 6 *
                            (2 * wa * wa.transpose() + wa * wb.transpose() +
                             wb * wa.transpose() + 2 * wb * wb.transpose());
  return (W + W.transpose()) / 2;
}

/// ∫ w_k g(x) ds by 3-point Gauss, each direction of g multiplied by `scale` (t, k·t, or
/// 0 for a direction that is left out).
Vector6d gauss_load(const CoverSpace& space, Id e, const Vec2& a, const Vec2& b,
                    const BoundaryField& g, const Vec2& scale) {
  const double L = (b - a).norm();
  Vector6d f = Vector6d::Zero();
  for (int q = 0; q < 3; ++q) {
    const Vec2 x = a + kGaussXi[q] * (b - a);
    const Eigen::Vector3d w = weights3(space, e, x);
    const Vec2 v = g(x).cwiseProduct(scale) * (kGaussW[q] * L);
    for (int k = 0; k < 3; ++k) f.segment<2>(2 * k) += w[k] * v;
  }
  return f;
}

}  // namespace

Vector6d segment_load(const CoverSpace& space, Id e, const Vec2& a, const Vec2& b,
                      const BoundaryField& traction, double thickness) {
  return gauss_load(space, e, a, b, traction, Vec2::Constant(thickness));
}

Matrix6d segment_penalty(const CoverSpace& space, Id e, const Vec2& a, const Vec2& b,
                         double k, bool fix_x, bool fix_y, double thickness) {
  const Eigen::Matrix3d W = k * thickness * weight_products(space, e, a, b);
  Matrix6d K = Matrix6d::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      if (fix_x) K(2 * i, 2 * j) = W(i, j);
      if (fix_y) K(2 * i + 1, 2 * j + 1) = W(i, j);
    }
  return K;
}

Vector6d segment_penalty_rhs(const CoverSpace& space, Id e, const Vec2& a, const Vec2& b,
                             double k, bool fix_x, bool fix_y, const BoundaryField& u_bar,
                             double thickness) {
  const Vec2 scale(fix_x ? k * thickness : 0.0, fix_y ? k * thickness : 0.0);
  return gauss_load(space, e, a, b, u_bar, scale);
}

Matrix6d segment_dashpot(const CoverSpace& space, Id e, const Vec2& a, const Vec2& b,
                         double normal_impedance, double shear_impedance, double thickness) {
  const Eigen::Matrix3d W = thickness * weight_products(space, e, a, b);
  const Vec2 d = b - a;
  const double L = d.norm();
  if (L == 0) return Matrix6d::Zero();
  const Vec2 s = d / L;
  const Vec2 n(s.y(), -s.x());
  // Traction of the dashpot: -(c_n n nᵀ + c_s s sᵀ) u̇, the same 2×2 at every point.
  const Eigen::Matrix2d Z = normal_impedance * n * n.transpose() +
                            shear_impedance * s * s.transpose();
  Matrix6d C;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) C.block<2, 2>(2 * i, 2 * j) = W(i, j) * Z;
  return (C + C.transpose()) / 2;
}

}  // namespace nmmkit::nmm
